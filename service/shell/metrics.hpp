#pragma once
// The service's Prometheus endpoint (docs/service.md, "Metrics"): an HTTP listener of its own
// (prometheus-cpp's exposer, /metrics in the text format) fed once per worker-loop pass from
// what the loop already has: the events it took from the ingest queue, the engine's output and
// monitors, the ingest's counters. No prometheus type leaves metrics.cpp.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "fdi/service/engine.hpp"

namespace fdi::service {

class Metrics {
 public:
  /// Listens on `listen` ("IPV4:PORT", checked by config::listen_address_problem; port 0: a
  /// free one, see port()) and registers one series set per group of `cfg`. Throws
  /// std::runtime_error when it cannot listen (address in use, not this host's).
  Metrics(const std::string& listen, const config::ServiceConfig& cfg);
  ~Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  /// The TCP port it listens on (the one the kernel chose when the address said 0).
  int port() const;

  /// One worker-loop pass, after the publisher wrote `out`: `batch` is what the loop took from
  /// the ingest queue this pass (its size is the queue's depth then), `counters` the ingest's
  /// totals, `engine` gives each group's current health. Counters follow the totals (never
  /// decrease); the latency of each recovered estimate is measured now, as Recovered's
  /// latency_ns is (wall clock minus the newest sample's timestamp).
  void update(const std::vector<Event>& batch, const EngineOutput& out, const IngestCounters& counters, const Engine& engine);

  /// fdi_ownership_owner{group}: whether this instance's writers own the group's streams now
  /// (1 at start: a lone instance owns them; the hot-standby code sets it).
  void set_owner(std::size_t group, bool owner);
  /// fdi_ownership_strength: this instance's DDS ownership strength.
  void set_ownership_strength(long strength);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fdi::service
