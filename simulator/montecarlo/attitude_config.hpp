#pragma once
// The attitude-cost study schema (`attitude_study:`, configs/studies/attitude_cost.yaml): what a
// rate fault costs the attitude on real flights, through the generic reader.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/config/reader.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/simulation/recording_trial.hpp"

namespace fdi::config {

/// A study: recordings replayed through a group with a step on one unit axis; per run (unit,
/// axis and onset drawn per run seed, as the real-data experiments draw them), the attitude
/// integrated from the onset by several estimators, each against its own fault-free twin.
struct AttitudeStudy {
  std::string name;
  std::string file;                                 // the study file (for messages)
  GroupModel group;
  std::vector<recording::RecordingRef> recordings;  // in the list's order
  std::optional<recording::RecordingFormat> format;  // the `recording_format:` key, if any
  std::uint64_t seed = 1;
  long runs_per_recording = 4;
  RecordingFaultPlan fault;                   // a step on one axis; its magnitude is swept
  std::string fault_source;                   // file:line of the fault entry
  std::vector<double> magnitudes_deg_s;       // the step's magnitudes, ascending
  double horizon_s = 10.0;                    // the error is taken over [onset, onset + horizon]
  std::vector<double> report_times_s;         // error reported at these times after the onset (and the horizon)
  std::vector<double> isolation_delays_s;     // the drop sweep: the faulty unit dropped d after the onset
  double plot_magnitude_deg_s = 10.0;         // the magnitude of the error-vs-time plot
};

/// The value of an `attitude_study:` key. Fails (file:line: key) on anything that does not fit:
/// the fault must be a step on one axis (target: axis) with magnitude_deg_s a number or a list,
/// its onset window must leave horizon_s before the end, the group must be one of 3-axis units
/// with an isolation plugin.
AttitudeStudy attitude_study_from(const Node& c);
AttitudeStudy load_attitude_study(const std::string& path);
AttitudeStudy parse_attitude_study(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

}  // namespace fdi::config
