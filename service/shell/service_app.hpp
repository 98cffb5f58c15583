#pragma once
// fdi-service as an Application: ingest (DDS reader) -> engine (pure) -> publisher (DDS
// writers), one worker thread (run()) between them, and systemd's notify protocol.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fdi/dds/domain.hpp"
#include "fdi/service/engine.hpp"
#include "fdi/service/service_config.hpp"
#include "ingest.hpp"
#include "metrics.hpp"
#include "publisher.hpp"
#include "fdi/dds/stall_clock.hpp"
#include "standby.hpp"
#include "fdi/service/isolation_keeper.hpp"
#include "systemd_notify.hpp"

namespace fdi::service {

class ServiceApp {
 public:
  /// Loads the plugins (throws PluginError), restores the persisted isolations (throws
  /// StateError: a state file that cannot be trusted), then makes the DDS entities (throws
  /// std::runtime_error); READY=1 is sent once all of them exist.
  ServiceApp(const config::ServiceConfig& cfg, int domain);
  ~ServiceApp();
  ServiceApp(const ServiceApp&) = delete;
  ServiceApp& operator=(const ServiceApp&) = delete;

  /// The worker loop, until stop(): events -> engine -> publisher, the watchdog fed each pass.
  void run();
  /// Async-signal-safe.
  void stop() { stop_.store(true); }

 private:
  /// Runs the commands received since the last pass, logs and answers each.
  void run_commands(EngineOutput& out);

  Engine engine_;  // first: it owns the config (engine_.config()) the others are made from
  IsolationKeeper isolations_;  // persisted isolations: restored before any DDS entity exists
  bool restored_ = false;
  std::unique_ptr<Metrics> metrics_;  // the Prometheus endpoint (`metrics:`; null: none), before any DDS entity
  /// Everything DDS: one participant and what is made on it. Made again (rejoin()) after the
  /// process was stopped longer than its participant lease.
  struct Shell {
    Shell(const config::ServiceConfig& cfg, int domain, std::int64_t start_ns);
    dds::Domain domain;
    std::int64_t lease_ns;  // the participant lease it announces (read once: get_qos() copies the whole QoS)
    HealthPublisher publisher;
    StandbyWatch standby;  // hot standby: who owns each group's outputs, adopted isolations, holds
    CommandChannel commands;
    Ingest ingest;  // last: its listener hands events over as soon as the reader exists
  };
  /// The ingest's totals since start: the ones of the shells before this one plus its own.
  IngestCounters counters() const { return carried_.plus(shell_->ingest.counters()); }
  /// Leaves the domain and joins it again with a new participant (Engine and state kept).
  void rejoin(std::int64_t stalled_ns);

  int domain_id_;
  std::unique_ptr<Shell> shell_;
  IngestCounters carried_;  // the totals of the shells before this one
  std::vector<ReceivedCommand> command_batch_;
  dds::StallClock stall_clock_;
  SystemdNotifier notifier_;
  std::atomic<bool> stop_{false};
  std::int64_t hang_after_ns_ = -1;  // test hook FDI_TEST_HANG_WORKER_AFTER_MS (-1: off)
};

}  // namespace fdi::service
