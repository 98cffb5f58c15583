#pragma once
// One Monte Carlo trial of the detection protocols (digest sec. 8), pure: everything it
// needs is passed in, the result depends only on the trial and its seed.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/simulation/faults.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/runtime/isolation.hpp"
#include "fdi/simulation/sensor_model.hpp"
#include "fdi/simulation/statistics.hpp"
#include "fdi/simulation/trajectory.hpp"

namespace fdi {


/// The group's helper channels as one sensor assembly: helper_count channels on the helper
/// axis with the helper spec (none when the group has no helper).
SensorArray make_helper_array(const GroupModel& group, double dt_s, std::uint64_t seed);

struct DetectionTrial {
  GroupModel group;
  Trajectory trajectory;
  double duration_s = 600.0;
  std::optional<FaultSpec> fault;    // none: a false-alarm run
  std::vector<double> taus_deg_s;    // every threshold evaluated on the same run
};

struct TrialOutcome {
  /// Per tau: first epoch k at or after the fault onset (or from the start when there is no
  /// fault) with statistic > tau, or -1.
  std::vector<long> first_alarm_k;
  /// Per tau: whether an alarm was raised before the onset (a false alarm in a fault run).
  std::vector<bool> alarm_before_onset;
  double max_statistic = 0.0;  // over the whole run
  long onset_k = 0;
};

/// Seed of run r of an experiment with master seed s (independent of thread layout).
inline std::uint64_t run_seed(std::uint64_t master_seed, std::uint64_t run_index) {
  return derive_seed(master_seed, run_index, 0x5EEDULL);
}

TrialOutcome run_detection_trial(const DetectionTrial& trial, std::uint64_t seed);

/// Delay convention: the onset sample counts as one sample of delay, as in the thesis's
/// tables (its fastest detections read 0.03 s with a 3-sample filter delay):
/// delay_s = (k_alarm - k_onset + 1) * dt.
inline double detection_delay_s(long k_alarm, long k_onset, double dt_s) {
  return static_cast<double>(k_alarm - k_onset + 1) * dt_s;
}

struct DetectionSummary {
  long runs = 0;
  long detections = 0;        // alarm at or after onset (all alarms when there is no fault)
  long pre_onset_alarms = 0;  // runs with an alarm before the onset
  Interval cp{0.0, 0.0};      // Clopper-Pearson 95 % of detections / runs
  RunningStats delay_s;       // over detected runs
  RunningStats magnitude_at_detection_deg_s;  // ramp: slope * delay (as the thesis reports)
  double rate() const { return runs ? static_cast<double>(detections) / static_cast<double>(runs) : 0.0; }
};

/// One isolation run (protocols WI / SI / RI): detection on the mains, then the strategy
/// (only after detection), stopped at the first isolation. A fault in a helper channel
/// (fault.channel >= the mains' count; the aux sensor, or cluster member channel - n_main) is
/// the helper-health protocol: the run goes on to its end after the helper is reported, and
/// stops at the first main isolated (which is then a wrong isolation).
struct IsolationTrial {
  GroupModel group;   // with helper and isolation settings
  Trajectory trajectory;
  double duration_s = 60.0;
  FaultSpec fault;
};

struct IsolationOutcome {
  long onset_k = 0;
  long detect_k = -1;    // first alarm (any time)
  long isolate_k = -1;   // first isolation (any time)
  int isolated = -1;     // channel isolated (group.h.rows() = the helper)
  long helper_k = -1;    // helper-fault trials: first epoch the helper was reported faulty
                         // (isolated as one channel, or the faulty cluster member excluded)
  bool members_falsely_excluded = false;  // a healthy cluster member was excluded
  // the strategy's fault estimate at that isolation (or helper report), if it makes one
  FaultClass estimated_class = FaultClass::none;
  long estimated_onset_k = -1;
  bool strategy_error = false;
  std::string error;
};

IsolationOutcome run_isolation_trial(const IsolationTrial& trial, IsolationStrategy& strategy, std::uint64_t seed);

struct IsolationSummary {
  long runs = 0;
  long correct = 0;
  long wrong = 0;            // a healthy main or the helper isolated (helper faults: any main)
  long strategy_errors = 0;
  long member_false_exclusions = 0;  // runs in which a healthy cluster member was excluded
  long false_alarm_runs = 0;         // runs with an alarm before the onset (a false alarm)
  Interval cp_false_alarm{0, 0};
  Interval cp_correct{0, 0};
  Interval cp_wrong{0, 0};
  RunningStats delay_s;      // over correct isolations
  RunningStats magnitude_at_isolation_deg_s;  // ramp: slope * delay
  // Fault estimates, over correct isolations whose strategy made one (estimated != none):
  long estimated = 0;
  long class_correct = 0;        // the estimated class is the injected fault's (expected_class)
  RunningStats onset_error_s;    // estimated onset - true onset
};
/// The class a fault estimate should report for an injected fault mode (none: no single class,
/// e.g. cyclic or saturation).
FaultClass expected_class(FaultType t);
IsolationSummary summarize_isolation(const IsolationTrial& trial, const std::vector<IsolationOutcome>& outcomes);

/// Folds the outcomes for threshold index tau_index of a trial.
DetectionSummary summarize_detection(const DetectionTrial& trial,
                                     const std::vector<TrialOutcome>& outcomes, std::size_t tau_index);

}  // namespace fdi
