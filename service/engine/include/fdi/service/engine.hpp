#pragma once
// The service's engine: no DDS, no clock read inside (now_ns comes in). It owns one
// GroupMonitor per configured group, consumes transport-neutral events (a sample, a channel
// lost), and produces what the publisher writes (recovered estimates every epoch, health on
// change and at the heartbeat, a calibrating strategy's estimates once per second and on each
// change of its state) and what the service logs (one line per change, the estimates when a
// calibration completes, rejected samples and dropped events at most once per second).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fdi/model/calibration.hpp"
#include "fdi/service/narrated_count.hpp"
#include "fdi/service/service_config.hpp"
#include "fdi/runtime/group_monitor.hpp"

namespace fdi::service {

/// One item from the ingest: a sample off the wire, or the transport's news that a channel is
/// lost (reason::lost_timeout, reason::writer_gone). arrival_ns is the receiver's steady clock.
/// A unit_sample event is one stamped sample of a 3-axis unit of a `timing: stamp` group:
/// channel is the unit's index, unit_values its three axes, timestamp_ns its stamp (ns since the
/// Unix epoch) and stamp_clock_ns the receiver's wall clock when it was taken off the wire.
struct Event {
  enum class Kind { sample, lost, unit_sample } kind = Kind::sample;
  int group = -1;  // index into the config's groups
  int channel = -1;
  std::uint64_t epoch = 0;
  double value = 0.0;
  std::int64_t timestamp_ns = 0;
  std::int64_t arrival_ns = 0;
  std::uint32_t reason = 0;
  std::uint64_t source = 0;  // stable id of the sample's writing participant (ingest's source_id); 0: unknown
  std::array<double, 3> unit_values{};  // unit_sample
  std::int64_t stamp_clock_ns = 0;      // unit_sample
};

/// What the ingest counted so far (totals since start), reported with each step.
struct IngestCounters {
  std::uint64_t unknown_group = 0;  // samples for a group id this service does not run
  std::uint64_t overrun = 0;        // samples dropped by the bounded queue
  std::uint64_t undecodable = 0;    // payloads that did not decode (dropped by the DDS reader)
  std::string last_unknown_group;
  /// These totals followed by `later`'s (counted since these were taken).
  IngestCounters plus(const IngestCounters& later) const {
    IngestCounters c;
    c.unknown_group = unknown_group + later.unknown_group;
    c.overrun = overrun + later.overrun;
    c.undecodable = undecodable + later.undecodable;
    c.last_unknown_group = later.last_unknown_group.empty() ? last_unknown_group : later.last_unknown_group;
    return c;
  }
};

enum class LogLevel { debug, info, warn, error };
struct LogLine {
  LogLevel level = LogLevel::info;
  std::string text;
};

struct HealthOut {
  std::size_t group = 0;
  GroupHealth health;
  std::uint64_t seq = 0;  // 1, 2, ... per group
  std::uint64_t unknown_group = 0;
  std::uint64_t queue_overrun = 0;
  std::uint64_t undecodable = 0;
};

struct RecoveredOut {
  std::size_t group = 0;
  RecoveredEstimate estimate;
};

struct CalibrationOut {
  std::size_t group = 0;
  CalibrationReport report;
};

/// A group's isolated main channels changed: what the shell persists (before it publishes).
struct IsolationsOut {
  std::size_t group = 0;
  std::vector<int> isolated;  // main channel ids, in order
};

/// One step's outputs; the caller clears it (capacity is kept: no allocation per step).
struct EngineOutput {
  std::vector<RecoveredOut> recovered;
  std::vector<HealthOut> health;
  std::vector<CalibrationOut> calibration;
  std::vector<IsolationsOut> isolations;
  std::vector<LogLine> logs;
  /// What would go on the wire (recovered, health, calibration), not written: an instance
  /// holding its outputs (hot standby). Isolations and logs stay.
  void drop_outputs() {
    recovered.clear();
    health.clear();
    calibration.clear();
  }
  void clear() {
    recovered.clear();
    health.clear();
    calibration.clear();
    isolations.clear();
    logs.clear();
  }
};

/// An operator command as the engine runs it (the shell decodes fdi/command, checks who may
/// send one, and loads SWITCH_STRATEGY's file).
struct CommandRequest {
  enum class Kind { clear_isolation, recalibrate, switch_strategy } kind = Kind::clear_isolation;
  std::string group;
  int channel = -1;         // clear_isolation: the main channel to release, -1 = every one
  GroupModel switch_to;     // switch_strategy: the group config it names, loaded
  std::string switch_file;  // and its path (for the reply)
};
struct CommandOutcome {
  bool accepted = false;
  std::string reason;  // why refused, or what was done
};

class Engine {
 public:
  /// Loads each group's isolation plugin (throws PluginError).
  explicit Engine(const config::ServiceConfig& cfg);

  const config::ServiceConfig& config() const { return cfg_; }
  std::size_t groups() const { return groups_.size(); }
  /// The index of a group id, -1 if this service does not run it.
  int group_index(const std::string& id) const;
  const GroupMonitor& monitor(std::size_t group) const { return *groups_[group].mon; }

  /// Hands one event to its group's monitor (an out-of-range group or channel is ignored).
  void consume(const Event& e);
  /// Processes every ready epoch of every group at now_ns and appends the outputs.
  void step(std::int64_t now_ns, const IngestCounters& counters, EngineOutput& out);

  /// Isolations persisted by an earlier run (main channel ids): the group starts with them
  /// (GroupMonitor::restore_isolations); returns those taken.
  std::vector<int> restore_isolations(std::size_t group, const std::vector<int>& channels);
  /// Isolations another instance of a hot-standby set reports (its health's isolated_channels)
  /// that this one lacks: taken as restored ones (no detection, no new-isolation line), and put
  /// in `out.isolations` so that the shell persists them; returns those taken.
  std::vector<int> adopt_isolations(std::size_t group, const std::vector<int>& channels, EngineOutput& out);
  /// Every group's health goes out at the next step (a takeover: subscribers get this
  /// instance's state at once, not at the next heartbeat).
  void republish_health();
  /// Runs one operator command (docs/service.md, "Operator commands"); a change of the
  /// isolated set shows in `out.isolations` (and in health at the next step).
  CommandOutcome execute(const CommandRequest& cmd, EngineOutput& out);

 private:
  struct Group {
    config::ServiceGroup cfg;
    StrategyFactory factory;  // the running strategy's (empty: none); CLEAR and RECALIBRATE re-create it
    std::unique_ptr<GroupMonitor> mon;
    std::vector<int> isolations;   // main channels isolated, as last put in EngineOutput::isolations
    std::size_t isolated_seen = 0; // pipeline's isolated list size then (cheap change test per step)
    std::size_t restored = 0;      // isolations restored at start (not logged as new ones)
    bool published = false;
    std::int64_t last_health_ns = 0;
    std::uint64_t health_seq = 0;
    std::uint64_t rejected = 0;   // samples consumed and not accepted, since start
    NarratedCount rejected_log;   // of `rejected`
    NarratedCount conflict_log;   // of rejected.conflicting; reported(): its all-clear not yet told
    CalibrationReport calibration;  // the strategy's latest report (reused: no allocation per epoch)
    bool calibration_published = false;
    CalibrationState calibration_state = CalibrationState::none;  // as last published
    std::int64_t last_calibration_ns = 0;
  };
  // engine.cpp: stepping
  void poll_calibration(Group& g, std::size_t gi, std::uint64_t newest_epoch, std::int64_t now_ns, EngineOutput& out) const;
  void note_isolations(Group& g, std::size_t gi, EngineOutput& out);
  // engine_commands.cpp: the operator commands
  CommandOutcome clear(Group& g, std::size_t gi, int channel, EngineOutput& out);
  CommandOutcome recalibrate(Group& g);
  CommandOutcome switch_strategy(Group& g, const CommandRequest& cmd);
  // narration.cpp: the log lines (counts through NarratedCount)
  void log_changes(const Group& g, const GroupHealth& h, std::vector<LogLine>& logs) const;
  void log_calibration(const Group& g, std::vector<LogLine>& logs) const;
  void log_calibration_state(const Group& g, std::uint64_t epoch, std::vector<LogLine>& logs) const;
  void log_conflicts(Group& g, const GroupHealth& h, std::int64_t now_ns, std::vector<LogLine>& logs) const;
  void log_rejected(Group& g, const GroupHealth& h, std::int64_t now_ns, std::vector<LogLine>& logs) const;
  void log_ingest(const IngestCounters& counters, std::int64_t now_ns, std::vector<LogLine>& logs);

  config::ServiceConfig cfg_;
  std::vector<Group> groups_;
  std::vector<RecoveredEstimate> scratch_;
  std::uint64_t overrun_logged_ = 0;  // every drop is told (an error, not rate-limited)
  NarratedCount unknown_log_, undecodable_log_;
};

}  // namespace fdi::service
