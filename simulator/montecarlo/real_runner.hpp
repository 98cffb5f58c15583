#pragma once
// The real-data Monte Carlo (`fdi-montecarlo run` on an experiment with `recordings:`): every
// recording replayed through the group's pipeline (core/simulation/recording_trial.hpp), as it
// is (protocol false_alarm) or with faults injected (isolation), on a pool of threads. Run r of
// recording j uses recording_run_seed(seed, j, r) whatever the thread count and the sweep value:
// every value of a sweep sees the same onsets, units and axes (common random numbers).
#include <cstdint>
#include <string>
#include <vector>

#include "experiment_config.hpp"
#include "fdi/runtime/isolation.hpp"
#include "fdi/simulation/recording.hpp"
#include "fdi/simulation/recording_trial.hpp"
#include "runner.hpp"

namespace fdi::mc {

struct Options;

/// A ConfigError at `source` ("file:line": a RecordingRef's or a fault entry's) naming `key`.
[[noreturn]] void fail_at(const std::string& source, const std::string& key, const std::string& message);
/// CPU seconds used by this process so far (user + system).
double process_cpu_seconds();

/// A recording left out of a run, and why (too short for the onset window).
struct SkippedRecording {
  std::string name;
  std::string path;
  std::string reason;
};
struct FittingRecordings {
  std::vector<Recording> recordings;     // the list's order, the skipped ones left out
  std::vector<SkippedRecording> skipped;  // the list's order
};

/// Recordings in memory, in the list's order (loaded on `threads` threads), each checked against
/// the group. With an onset window, one too short for it is skipped (its reason kept); when
/// every one is, that is an error. Errors name `top_key`.recordings or
/// `top_key`.fault.onset_window_s at the entry's / the fault's line.
FittingRecordings load_fitting_recordings(const std::vector<recording::RecordingRef>& refs, const GroupModel& group,
                                          const RecordingFaultPlan* window, const std::string& fault_source,
                                          const std::string& top_key, int threads);

/// The experiment's recordings in memory, in the list's order (loaded on `threads` threads).
/// Throws a ConfigError naming the list entry when one does not fit the group (units, rate), or
/// when every one is too short for the fault's onset window (those that are are skipped);
/// RecordingError on unreadable data.
FittingRecordings load_experiment_recordings(const config::ExperimentConfig& e, int threads);

/// "skipped recording 'x' (path): why" lines, one per skipped recording, for stderr and reports.
std::string skipped_lines(const std::vector<SkippedRecording>& skipped, const std::string& indent);

/// One fault-free replay of a recording (false_alarm protocol; the calibration report).
struct RecordingReplay {
  std::string name;
  std::string source;
  double duration_s = 0.0;
  RecordingOutcome outcome;
};

/// One swept value of the isolation protocol: every run of every recording.
struct RealIsolationRow {
  double value = 0.0;  // the swept value (NaN when nothing is swept)
  long runs = 0;
  long correct = 0;
  long wrong = 0;
  long wrong_with_target = 0;  // wrong first commits that still held a faulty channel
  long missed = 0;
  long false_alarms = 0;       // runs with an alarm before the onset
  long strategy_errors = 0;
  std::vector<double> delays_s;  // of the correct isolations, ascending (detection_delay_s)
};

/// What the re-timing (an experiment's `retime:`) did to one unit, summed over the distinct
/// re-timed replays (each run of each recording once: every value of a sweep sees the same).
struct RetimeUnitTotals {
  std::string unit;
  long replays = 0;
  double rate_min_hz = 0.0, rate_max_hz = 0.0;  // of the drawn rates
  long burst_max = 0;
  long samples = 0, dropped = 0, not_recorded = 0, late = 0, bad_injected = 0;
  RetimerCounters retimer;
  long absent_epochs = 0;  // grid epochs without a value from this unit
  long grid_epochs = 0;    // grid epochs replayed (the recordings' lengths)
  double change_sq_sum = 0.0;  // (re-timed - recorded)^2 summed [(deg/s)^2]
  long change_n = 0;
};
struct RetimeTotals {
  bool on = false;
  std::vector<RetimeUnitTotals> units;
};

/// A recording's own bad samples (its load report), summed per unit over the recordings.
struct RecordingBadTotals {
  std::string unit;
  long rows = 0, non_finite = 0, time_not_after = 0, dropped = 0;
};

struct RealResult {
  std::vector<RecordingReplay> replays;  // false_alarm protocol, or asked for (calibration)
  std::vector<RealIsolationRow> rows;    // isolation protocol
  double data_s = 0.0;                   // seconds of data replayed, all trials
  double wall_s = 0.0;
  double cpu_s = 0.0;  // process CPU time of the runs (all threads): the per-core cost on a shared machine
  int threads = 1;
  long trials = 0;
  long recordings = 0;
  double recorded_s = 0.0;  // total length of the recordings
  std::vector<SkippedRecording> skipped;  // recordings of the list left out (not in `recordings`)
  RetimeTotals retime;                    // experiments with `retime:`
  std::vector<RecordingBadTotals> recording_bad;  // per unit
};

struct RealRunSettings {
  long runs_per_recording = 40;
  std::uint64_t seed = 1;
  int threads = 1;
  /// isolation protocol: also replay each recording once without a fault (for its calibration
  /// report); the false_alarm protocol always does.
  bool fault_free_replays = false;
};

/// Runs the experiment. `factory` makes one strategy per trial (an empty factory: none).
RealResult run_real_experiment(const config::ExperimentConfig& e, const std::vector<Recording>& recordings,
                               const StrategyFactory& factory, const RealRunSettings& settings,
                               const ProgressFn& progress = {});

/// `fdi-montecarlo run` on a real-data experiment: Markdown on stdout (the tables, then the
/// elapsed time and the real-time factor), CSV to --out, calibration reports to --calibration-out.
int cmd_run_real(const Options& o, const config::ExperimentConfig& e);

}  // namespace fdi::mc
