#pragma once
// The Monte Carlo experiment schema (configs/experiments/*.yaml), through the generic reader.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/sim_config/fault_config.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/recording_trial.hpp"
#include "fdi/simulation/retimed_recording.hpp"
#include "fdi/simulation/trajectory.hpp"

namespace fdi::config {

enum class Protocol { false_alarm, detection, isolation };

/// A Monte Carlo experiment: a group, a protocol and a sweep. With a `recordings:` list it is
/// a real-data experiment: the recordings replace the simulated sensors and trajectory
/// (duration_s, trajectory, runs and tau_deg_s are not used), protocol false_alarm (each
/// recording replayed once, as it is) or isolation (runs_per_recording fault runs of each).
struct ExperimentConfig {
  std::string name;
  GroupModel group;
  Protocol protocol = Protocol::false_alarm;
  long runs = 300;
  std::uint64_t seed = 1;
  double duration_s = 600.0;
  Trajectory trajectory;
  std::vector<double> taus_deg_s;
  std::optional<FaultSpec> fault;  // base fault (detection protocol)
  std::string sweep_parameter;     // fault parameter swept, e.g. "magnitude_deg_s" ("" = none)
  std::vector<double> sweep_values;

  // Real-data experiments.
  std::vector<recording::RecordingRef> recordings;  // non-empty: a real-data experiment
  long runs_per_recording = 40;                      // isolation protocol
  std::optional<RecordingFaultPlan> recording_fault; // isolation protocol (the sweep as above)
  std::string fault_source;                          // file:line of the fault entry
  /// `retime:` (optional): every unit of every run on its own clock, resampled onto the group's
  /// grid before the pipeline (core/simulation/retimed_recording.hpp; docs/real-data.md).
  std::optional<RetimeSpec> retime;
  bool real_data() const { return !recordings.empty(); }
};

/// The fault entry of a real-data experiment: {type (a FaultType or dropout), target: axis |
/// unit, unit: random | 1..N, axis: random | x | y | z (axis target), onset_window_s: [start_s,
/// end_margin_s], duration_s, the mode's parameters}; one parameter may be a list (the sweep,
/// into sweep_key / sweep_values). start_s must not come before the group's isolation setting
/// calibration_s, when it has one.
RecordingFaultPlan recording_fault_from(const Node& f, const GroupModel& group, std::string* sweep_key,
                                        std::vector<double>* sweep_values);

/// The `retime:` block of a real-data experiment: {rate_hz: [min, max] (log-uniform) | rates_hz:
/// [a set], drift_ppm, jitter_ms, burst_samples: N | [min, max], delivery_ms, drop_probability,
/// late_probability, late_ms, bad_sample_probability, max_gap_ms, future_tolerance_ms}, every key
/// optional (RetimeSpec's defaults).
RetimeSpec retime_from(const Node& r);

/// The value of an `experiment:` key.
ExperimentConfig experiment_from(const Node& c);
ExperimentConfig load_experiment(const std::string& path);
ExperimentConfig parse_experiment(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

}  // namespace fdi::config
