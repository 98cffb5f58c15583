#pragma once
// One real-data trial: a Recording (a multi-unit log in memory) replayed through the FDI
// pipeline of a group of 3-axis units, with an optional fault injected into one axis or into
// one whole unit. Pure: the group, the recording, the strategy and the seed are passed in; the
// result depends on nothing else (the runner may spread trials over threads freely).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdi/model/calibration.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/runtime/isolation.hpp"
#include "fdi/runtime/pipeline.hpp"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/recording.hpp"
#include "fdi/simulation/rng.hpp"

namespace fdi {

/// What a recording fault hits: one channel (a unit's axis) or the unit's three channels.
enum class FaultTarget { axis, unit };
const char* to_string(FaultTarget t);

/// A fault as one recording run injects it.
struct RecordingFault {
  /// Mode and parameters (spec.channel is not used). onset_s counts from the recording's first
  /// epoch; duration_s = 0 keeps the fault to the end. A unit fault gives each of its three
  /// channels its own FaultInjector with this spec (same onset; independent noise streams).
  FaultSpec spec;
  /// Instead of spec.type: the target's samples are absent (the pipeline's present = 0) from
  /// the onset for duration_s (0 = to the end), as a dropped link would leave them.
  bool dropout = false;
  FaultTarget target = FaultTarget::axis;
  int unit = 0;  // 0-based unit of the group
  int axis = 0;  // 0, 1, 2 = x, y, z (axis target only)
};
/// "step", ..., or "dropout".
std::string fault_mode_name(const RecordingFault& f);

/// The channels the fault hits (one, or the unit's three), ascending.
std::vector<int> fault_channels(const GroupModel& group, const RecordingFault& f);

/// Called after every epoch's pipeline step (ready or not): k, the channel values fed to the
/// pipeline (faulty), the same epoch without the fault, the present flags fed to it (the
/// recording's, with a dropout applied), and the pipeline's output. Arrays hold one value per
/// channel of the group.
using RecordingEpochFn = std::function<void(long k, const double* raw, const double* clean,
                                            const std::uint8_t* present, const PipelineOutput& out)>;

struct RecordingTrialOptions {
  /// A Monte Carlo fault run ends at its first isolation, or when the strategy fails: its
  /// outcome is then known. false: the whole recording is replayed (studies of what follows).
  bool stop_at_first_isolation = true;
  /// Keep the strategy's calibration report from the first ready epoch on which it is no
  /// longer `calibrating` (its end of calibration; the last one if it never ends).
  bool capture_calibration = false;
  RecordingEpochFn on_epoch;  // optional
};

struct RecordingOutcome {
  long epochs = 0;          // epochs replayed (fewer than the recording's when it stopped early)
  long onset_k = -1;        // first faulty epoch; -1 without a fault
  long alarm_k = -1;        // first epoch with an alarm (any time)
  long isolate_k = -1;      // first epoch that committed channels (any time)
  std::vector<int> first_isolated;  // the channels of that first commit, ascending
  std::vector<int> isolated;        // every channel isolated by the end of the run, in order
  bool correct = false;     // first commit at or after the onset and exactly the fault's channels
  bool false_alarm = false; // an alarm before the onset (fault runs)
  /// A wrong first commit that still holds a faulty channel (the whole unit for an axis fault,
  /// part of the unit for a unit fault).
  bool wrong_with_target = false;
  long alarms = 0;          // alarm episodes: epochs whose alarm rose (ready epochs)
  long isolations = 0;      // epochs that committed channels (a whole unit at once counts once)
  bool strategy_error = false;
  std::string error;        // the strategy's message when it failed (it is then disabled)
  bool has_calibration = false;
  CalibrationReport calibration;
  long calibration_k = -1;  // the epoch it was taken at (its own k may be another, or -1)
  bool faulted() const { return onset_k >= 0; }
  bool wrong() const { return isolate_k >= 0 && !correct; }
  bool missed() const { return isolate_k < 0; }
};

/// Replays `recording` through an FdiPipeline of `group` and `strategy` (may be null: detection
/// and estimation only). The recording's unit u feeds the group's unit u: its channels
/// units[u].first_channel + axis; the recording's present flags are honoured. Throws ModelError
/// when the two do not fit (unit count, sample rates more than 0.1 % apart, a group with
/// single-axis sensors or a helper) or when the fault does not (unit, axis, parameters). The seed drives the fault's
/// noise (erratic) only.
RecordingOutcome run_recording_trial(const GroupModel& group, const Recording& recording,
                                     std::unique_ptr<IsolationStrategy> strategy,
                                     const std::optional<RecordingFault>& fault, std::uint64_t seed,
                                     const RecordingTrialOptions& options = {});

/// Throws ModelError when `recording` cannot be replayed through `group` (see above).
void check_recording_fits(const GroupModel& group, const Recording& recording);

/// A fault entry of a real-data experiment: the mode and its parameters, what it targets, and
/// how run r draws its unit, axis and onset.
struct RecordingFaultPlan {
  FaultSpec spec;             // onset_s unused (drawn)
  bool dropout = false;
  FaultTarget target = FaultTarget::axis;
  int unit = -1;              // 0-based, or -1: drawn uniformly per run
  int axis = -1;              // 0..2, or -1: drawn uniformly per run (axis target)
  double onset_start_s = 0.0;       // the onset is uniform in [start, duration - end_margin]
  double onset_end_margin_s = 0.0;
};

/// Run r's fault: unit, axis and onset drawn from `run_seed` (always all three, in this
/// order, so that fixing one does not change the others). The same seed gives the same draw
/// whatever the mode's parameters: every value of a sweep sees the same onsets and targets
/// (common random numbers). Throws ModelError when the recording is too short for the window.
RecordingFault draw_recording_fault(const RecordingFaultPlan& plan, int units, double duration_s,
                                    std::uint64_t run_seed);

/// Seed of run r of recording j in an experiment with master seed s: independent of the
/// thread layout and of the sweep value.
inline std::uint64_t recording_run_seed(std::uint64_t master_seed, std::uint64_t recording_index,
                                        std::uint64_t run_index) {
  return derive_seed(master_seed, recording_index, run_index, 0x4EC0ULL);
}

}  // namespace fdi
