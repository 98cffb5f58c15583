#pragma once
// One sensor group as the service runs it, pure: samples and the receiver's clock go in,
// recovered estimates and a health report come out. The service (DDS), the tests and the
// benchmarks drive this same class.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fdi/runtime/epoch_aligner.hpp"
#include "fdi/runtime/unit_retimer.hpp"
#include "fdi/runtime/pipeline.hpp"
#include "fdi/runtime/source_ledger.hpp"

namespace fdi {

enum class GroupState : std::uint8_t { nominal, fault_detected, isolated, degraded, stale };
enum class ChannelState : std::uint8_t { ok, suspect, isolated, stale };
const char* to_string(GroupState s);
const char* to_string(ChannelState s);

/// Reason bits of a channel's status (same values as the IDL's REASON_* constants).
namespace reason {
constexpr std::uint32_t timeout = 1;
constexpr std::uint32_t lost_timeout = 2;  // the transport says the channel's source is overdue
constexpr std::uint32_t writer_gone = 4;   // the transport says the channel's writer is gone
constexpr std::uint32_t nan = 8;
constexpr std::uint32_t inf = 16;
constexpr std::uint32_t out_of_range = 32;
constexpr std::uint32_t duplicate = 64;
constexpr std::uint32_t out_of_order = 128;
constexpr std::uint32_t accused = 256;
constexpr std::uint32_t isolated = 512;
constexpr std::uint32_t helper_fault = 1024;
constexpr std::uint32_t warming_up = 2048;
/// Two sources delivered different values for one of the channel's recent epochs (set for
/// AlignerConfig::conflict_hold_ns after the last such sample; the channel is SUSPECT).
constexpr std::uint32_t conflicting_sources = 4096;
/// The reasons that say why a channel was lost, reported by the transport (not by our own timers).
constexpr std::uint32_t lost_bits = lost_timeout | writer_gone;
}  // namespace reason

struct ChannelHealth {
  ChannelState state = ChannelState::stale;
  std::uint32_t reasons = 0;
  std::uint64_t rejected = 0;
  std::uint64_t last_epoch = 0;
};

/// Samples rejected, per category (fdi/model/reject_categories.hpp: SampleVerdict's comments
/// say what each means), and epochs processed with a channel missing.
struct RejectCounters {
#define FDI_REJECT_FIELD(name) std::uint64_t name = 0;
  FDI_SAMPLE_REJECT_CATEGORIES(FDI_REJECT_FIELD)
#undef FDI_REJECT_FIELD
  std::uint64_t incomplete_epochs = 0;
  /// The counter of a reject verdict; nullptr for accepted.
  std::uint64_t* of(SampleVerdict v);
  std::uint64_t of(SampleVerdict v) const;
  /// Every rejected sample (the categories above; not incomplete_epochs).
  std::uint64_t total() const;
};

struct GroupHealth {
  GroupState state = GroupState::stale;
  double statistic = 0.0;   // unit of the group (deg/s for gyros)
  double threshold = 0.0;
  bool can_detect = false;
  int isolated_channel = -1;
  std::vector<int> isolated_channels;
  double isolation_delay_s = -1.0;  // first alarm -> isolation, of the last isolation
  std::uint64_t detection_epoch = 0;
  std::uint64_t last_epoch = 0;
  std::string strategy;
  bool strategy_disabled = false;
  std::string strategy_error;
  std::vector<ChannelHealth> channels;
  RejectCounters rejected;
  double gdop = 0.0;
  bool helper_fault = false;
  /// The strategy's fault estimate (channel -1: none): the current fault's while detected,
  /// then the last one (as it was at its isolation) until the next detection.
  FaultEstimate fault;  // onset_k >= 0 once an estimate exists
  /// Sample time [ns] of fault.onset_k: the estimating epoch's newest sample time minus the
  /// epochs since the onset.
  std::int64_t fault_onset_timestamp_ns = 0;
};

struct RecoveredEstimate {
  std::uint64_t epoch = 0;        // the epoch the filtered estimate belongs to
  std::uint64_t input_epoch = 0;  // newest epoch consumed
  std::int64_t source_timestamp_ns = 0;
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();
  std::uint64_t used_mask = 0;
  double gdop = 0.0;
  Eigen::Matrix3d covariance_deg2_s2 = Eigen::Matrix3d::Zero();  // of `estimate` (PipelineOutput::estimate_cov_deg2_s2), in the group's unit squared ((m/s^2)^2 for accelerometers)
  GroupState state = GroupState::nominal;
};

/// The latest conflicting sample of a group: which channel and epoch, the value kept (the
/// first received) and the other one.
struct SourceConflict {
  int channel = -1;  // -1: none yet
  std::uint64_t epoch = 0;
  double first_value = 0.0;
  double other_value = 0.0;
};

/// What a published health said, to tell changes apart (and log them).
struct PublishedState {
  bool valid = false;  // false before the first publication
  GroupState state = GroupState::stale;
  std::vector<ChannelState> channels;
  /// Per channel, its reasons & reason::lost_bits: why a channel is lost is news when it becomes
  /// known (a transport's loss event can arrive after the alignment timeout already
  /// made the channel STALE), while reasons that can change at the epoch rate (accused, a
  /// missed epoch, a rejected sample) are not.
  std::vector<std::uint32_t> lost_reasons;
  std::size_t isolations = 0;
  bool strategy_disabled = false;
  bool helper_fault = false;
};

class GroupMonitor {
 public:
  GroupMonitor(std::string id, const GroupModel& group, std::unique_ptr<IsolationStrategy> strategy,
               AlignerConfig aligner);

  const std::string& id() const { return id_; }
  int channels() const { return aligner_.channels(); }
  /// One sample off the wire; the verdict is counted (never thrown). source: a stable id of
  /// the writer (0: unknown). A sample for an epoch the channel already received (duplicate or
  /// out_of_order to the aligner) from another known source with another value is
  /// SampleVerdict::conflicting instead; the first value stays in the estimate.
  SampleVerdict on_sample(int channel, std::uint64_t epoch, double value, std::int64_t timestamp_ns,
                          std::int64_t now_ns, std::uint64_t source = 0);
  /// The transport lost the channel (reason::lost_timeout or reason::writer_gone): it is STALE
  /// at once, with that reason, until its next accepted sample. Taken as true: the transport
  /// filters its own false reports.
  void on_channel_lost(int channel, std::uint32_t why, std::int64_t now_ns);
  /// Units on their own clocks (a group whose units share no epoch counter): takes one sample
  /// of 3-axis unit `unit` (0-based, the group model's order) stamped stamp_ns on the common time
  /// base (ns since the Unix epoch), with `stamp_clock_now_ns` the receiver's clock on that base
  /// (its future check) and now_ns the monotonic arrival (the aligner's). The unit's UnitRetimer
  /// (made on its first sample; grid period from the group's sample rate, `retimer`'s gap and
  /// tolerance) resamples it onto the group's epoch grid (epoch k at k x period), and each epoch
  /// it completes goes to on_sample as the unit's three channels, stamped k x period. A bad stamp
  /// (repeated, backward, too far ahead) is counted on the unit's three channels, a non-finite
  /// value on its own channel; the sample is dropped. A unit the group lacks counts one
  /// unknown_channel. Returns the retimer's verdict.
  SampleVerdict on_unit_stamped(int unit, const double* values3, std::int64_t stamp_ns, std::int64_t stamp_clock_now_ns,
                                std::int64_t now_ns, std::uint64_t source = 0);
  /// Sets the retimers' gap and future tolerance (period_ns is the group's; before the first
  /// stamped sample).
  void set_retimer_config(const RetimerConfig& c) { retimer_cfg_ = c; }
  /// The retimer of `unit`, or nullptr before its first stamped sample.
  const UnitRetimer* retimer(int unit) const;
  /// Processes every epoch ready at now_ns; returns how many estimates were appended to out.
  int process(std::int64_t now_ns, std::vector<RecoveredEstimate>& out);
  /// The current health (recomputed at now_ns, so staleness shows without new samples).
  const GroupHealth& health(std::int64_t now_ns);
  /// True when the state, an isolation, any channel's state or why a channel is lost
  /// (reason::lost_bits) changed since the last call that returned true (the service publishes
  /// health then).
  bool changed_since_published(std::int64_t now_ns);
  /// The report as last computed by health() or changed_since_published() (no recompute).
  const GroupHealth& last_health() const { return health_; }
  /// The published state just before the latest change (what a log line says it came from).
  const PublishedState& previous_published() const { return previous_; }
  const FdiPipeline& pipeline() const { return pipeline_; }
  /// The strategy's calibration estimates now (false: it makes none).
  bool calibration(CalibrationReport& out) { return pipeline_.calibration(out); }
  /// The latest conflicting sample (channel -1: none since start); the count is in health's
  /// rejected.conflicting.
  const SourceConflict& last_conflict() const { return last_conflict_; }

  // Operator actions and restored state (FdiPipeline's, with health kept in step).
  /// Main channels isolated before this monitor started (a persisted verdict): out of the
  /// estimate and detection from the first epoch, reported ISOLATED. Returns those accepted
  /// (a channel out of range or given twice is skipped).
  std::vector<int> restore_isolations(const std::vector<int>& channels);
  /// Releases channel c (-1: all); see FdiPipeline::clear_isolation. Returns how many.
  int clear_isolation(int c);
  /// Another strategy for the group (isolations stay); health's `strategy` names it.
  void replace_strategy(std::unique_ptr<IsolationStrategy> strategy);
  /// The main channels isolated now, in order (the helper's verdict left out).
  std::vector<int> isolated_mains() const;

 private:
  void count(int channel, SampleVerdict v, std::int64_t now_ns);
  std::string id_;
  GroupModel group_;
  int n_main_;
  std::string strategy_name_;  // before pipeline_: its initializer sets it
  EpochAligner aligner_;
  FdiPipeline pipeline_;
  AlignerConfig cfg_;
  GroupHealth health_;
  std::vector<std::uint32_t> last_reject_reason_;
  std::vector<std::int64_t> last_reject_ns_;
  std::vector<std::uint32_t> lost_reason_;
  SourceLedger sources_;                        // who sent what, for the recent epochs
  std::vector<std::int64_t> last_conflict_ns_;  // per channel; kNever: none
  SourceConflict last_conflict_;
  bool detection_open_ = false;
  std::uint64_t detection_epoch_ = 0;
  AlignedEpoch scratch_;
  std::vector<double> main_raw_, helper_raw_;
  PublishedState published_;  // what was last published, to detect changes
  PublishedState previous_;   // and before that
  RetimerConfig retimer_cfg_;                         // period_ns from the group's rate
  std::vector<std::unique_ptr<UnitRetimer>> retimers_;  // per unit, made on its first stamped sample
};

}  // namespace fdi
