#pragma once
// `fdi-montecarlo attitude`: what a rate fault costs the attitude on real flights
// (docs/results/attitude_cost.md). Each run replays one recording with a step on one unit axis
// and integrates the attitude from the onset (core/simulation/attitude.hpp) with several
// estimators of the body rate, each against ITS OWN fault-free twin (the same estimator on the
// recording's clean values), so that the angle between the two is what the fault costs:
//   (a) the faulty unit alone;
//   (b) the plain mean of the units;
//   (c) the service's recovered rate (PipelineOutput::estimate_deg_s; its twin: a second
//       replay of the recording without the fault);
//   (d) the bias-corrected mean of the units with the faulty unit dropped d seconds after the
//       onset (a sweep of isolation delays), then the bias-corrected mean of the others.
// A unit without a sample at an epoch keeps its last value in (a); the means take the units
// that have one (the same in the faulty and the clean twin).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "attitude_config.hpp"
#include "csv.hpp"
#include "fdi/runtime/isolation.hpp"
#include "fdi/simulation/recording.hpp"
#include "fdi/simulation/recording_trial.hpp"
#include "runner.hpp"

namespace fdi::mc {

/// The estimators (a), (b), (c).
enum AttitudeEstimator { kFaultyUnit = 0, kPlainMean = 1, kService = 2 };
constexpr int kAttitudeEstimators = 3;
const char* estimator_label(int e);  // "(a) faulty unit alone", ...

/// One fault run of the study.
struct AttitudeRun {
  int recording = 0;
  int run = 0;
  RecordingFault fault;          // unit, axis, onset, magnitude
  long onset_k = 0;
  /// Per estimator: the attitude error (deg) after n steps from the onset, n = 0 .. horizon.
  std::array<std::vector<float>, kAttitudeEstimators> error_deg;
  /// The service's replay: first commit at or after the onset within the horizon.
  long isolate_k = -1;           // -1: none within the horizon
  bool correct = false;          // exactly the faulty channel(s)
  bool false_alarm = false;      // an alarm before the onset
  std::vector<int> first_isolated;
  /// (d), per isolation delay: the error at the horizon against the same estimator on the
  /// clean values, and against the clean bias-corrected mean of all the units.
  std::vector<double> drop_deg;
  std::vector<double> drop_vs_all_deg;
  std::vector<double> turned_deg;  // how far the body turned from the onset to the drop
};

struct AttitudeResult {
  std::vector<std::string> recordings;   // names, in the study's order
  std::vector<double> durations_s;
  std::vector<std::vector<int>> clean_isolated;  // per recording: channels the fault-free replay isolated
  std::vector<AttitudeRun> runs;         // magnitude-major: magnitude m, recording j, run r
  long horizon_n = 0;                    // steps of the horizon
  double dt_s = 0.0;
  double wall_s = 0.0, cpu_s = 0.0, data_s = 0.0;
  long replays = 0;
  int threads = 1;
  const AttitudeRun& at(std::size_t m, std::size_t j, std::size_t r, std::size_t recordings_n, std::size_t runs_n) const {
    return runs[(m * recordings_n + j) * runs_n + r];
  }
};

/// The study on recordings already loaded (in the study's order). `factory` makes the group's
/// strategy; its calibration report must hold each channel's bias_deg_s (imu_array's does).
AttitudeResult run_attitude_study(const config::AttitudeStudy& s, const std::vector<Recording>& recordings,
                                  const StrategyFactory& factory, int threads, const ProgressFn& progress = {});

/// The tables (Markdown). `plots`: the PNGs' paths as the Markdown should link them (may be empty).
std::string attitude_markdown(const config::AttitudeStudy& s, const AttitudeResult& r, const std::vector<std::string>& plots);
/// One row per run: errors at the report times and the horizon, the service's isolation.
CsvTable attitude_runs_csv(const config::AttitudeStudy& s, const AttitudeResult& r);
/// One row per run and isolation delay: (d).
CsvTable attitude_drop_csv(const config::AttitudeStudy& s, const AttitudeResult& r);
/// Error vs time after the onset at the plotted magnitude, and (d) vs magnitude x delay: the
/// two PNGs written (gnuplot), <name>_error_vs_time.png and <name>_drop_sweep.png in dir.
std::vector<std::string> plot_attitude(const config::AttitudeStudy& s, const AttitudeResult& r, const std::string& dir);

/// What the command line gave `attitude`.
struct AttitudeOptions {
  std::string file;
  std::string out_dir;      // tables (<name>.md, <name>_runs.csv, <name>_drop.csv) and plots
  std::string figures_dir;  // plots here instead of out_dir
  int threads = 0;          // 0: all cores
  bool quiet = false;
  // --figure: one replayed flight instead of the study
  std::string figure;       // the recording (directory), read with the study's recording_format
  int unit = 0;             // 1-based
  std::string axis;         // x | y | z
  double magnitude_deg_s = 0.0;
  double onset_s = -1.0;
};

/// The study (tables on stdout, files in --out-dir), or with --figure the figure of one flight
/// (real_flight_step.png in --figures-dir or --out-dir, a summary on stdout). attitude_commands.cpp.
int cmd_attitude(const AttitudeOptions& o);

}  // namespace fdi::mc
