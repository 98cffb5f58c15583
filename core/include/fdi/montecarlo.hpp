#pragma once
// One Monte Carlo trial of the detection protocols (digest sec. 8), pure: everything it
// needs is passed in, the result depends only on the trial and its seed.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/faults.hpp"
#include "fdi/filters.hpp"
#include "fdi/geometry.hpp"
#include "fdi/isolation.hpp"
#include "fdi/sensor_model.hpp"
#include "fdi/statistics.hpp"
#include "fdi/trajectory.hpp"

namespace fdi {

/// The isolation strategy chosen in a group's config: a plugin name and its own settings.
struct IsolationConfig {
  std::string plugin;  // "" = none (detection only)
  std::vector<std::pair<std::string, std::string>> params;  // flattened YAML subtree
  std::string source;  // "file:line" of the isolation key, for error messages
  /// "file:line" of each setting, parallel to params when loaded from a file (may be shorter
  /// when settings were added in code).
  std::vector<std::string> param_sources;
  /// The value of setting `key`, or nullptr.
  const std::string* find(const std::string& key) const {
    for (const auto& kv : params)
      if (kv.first == key) return &kv.second;
    return nullptr;
  }
  /// Sets `key` in place, or appends it (without a source) when the file does not have it.
  void set(const std::string& key, const std::string& value) {
    for (auto& kv : params)
      if (kv.first == key) {
        kv.second = value;
        return;
      }
    params.emplace_back(key, value);
  }
  /// Where `key` is set, or the isolation key's source.
  const std::string& source_of(const std::string& key) const {
    for (std::size_t i = 0; i < params.size() && i < param_sources.size(); ++i)
      if (params[i].first == key) return param_sources[i];
    return source;
  }
};

/// A sensor group: geometry, one spec per channel, filters and the detection threshold,
/// plus an optional helper (aux sensor or cluster on a 5th axis) used only for isolation.
struct GroupModel {
  std::string name;
  MatrixX3 h;
  std::vector<SensorSpec> sensors;
  FilterSpec filters;
  double sample_rate_hz = 100.0;
  double tau_deg_s = 4e-5;
  int helper_count = 0;                                   // 0, 1 (aux) or N (cluster)
  Eigen::Vector3d helper_axis = Eigen::Vector3d::Zero();  // shared by all helpers
  SensorSpec helper_spec;
  IsolationConfig isolation;
  double dt_s() const { return 1.0 / sample_rate_hz; }
  /// H with the helper axis appended as a last row (when there is a helper).
  MatrixX3 h_with_helper() const;
};

/// Throws ModelError if the group cannot be run (geometry, specs, filters, channel count).
void validate_group(const GroupModel& group);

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
