#include "service_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

namespace fdi::service {

namespace {
dds::SampleQos sample_qos(const config::ServiceConfig& cfg) {
  dds::SampleQos q;
  q.deadline_ms = cfg.deadline_ms;
  q.liveliness_lease_ms = cfg.liveliness_lease_ms;
  q.depth = std::max(64, cfg.alignment.buffer_epochs);
  return q;
}

std::vector<std::string> ids_of(const config::ServiceConfig& cfg) {
  std::vector<std::string> ids;
  for (const auto& g : cfg.groups) ids.push_back(g.id);
  return ids;
}

/// Per group, where its units' channels are: fdi/unit_sample unit u = channels first + 0..2.
std::vector<UnitLayout> units_of(const config::ServiceConfig& cfg) {
  std::vector<UnitLayout> layouts;
  for (const auto& g : cfg.groups) {
    UnitLayout l;
    for (const auto& u : g.group.units) l.push_back(u.first_channel);
    layouts.push_back(std::move(l));
  }
  return layouts;
}

spdlog::level::level_enum level_of(LogLevel l) {
  switch (l) {
    case LogLevel::debug: return spdlog::level::debug;
    case LogLevel::info: return spdlog::level::info;
    case LogLevel::warn: return spdlog::level::warn;
    case LogLevel::error: return spdlog::level::err;
  }
  return spdlog::level::info;
}
}  // namespace

ServiceApp::ServiceApp(const config::ServiceConfig& cfg, int domain)
    : engine_(cfg),
      domain_(domain, engine_.config().name, engine_.config().security),
      publisher_(domain_, engine_.config()),
      ingest_(domain_, ids_of(engine_.config()), sample_qos(engine_.config()), units_of(engine_.config())) {
  // Test hook (tests/integration/systemd_notify.sh): the worker loop stalls after this many
  // ms, as a hung worker would, so that the watchdog's silence can be checked. Not for use.
  if (const char* h = std::getenv("FDI_TEST_HANG_WORKER_AFTER_MS"); h && *h)
    hang_after_ns_ = std::strtoll(h, nullptr, 10) * 1'000'000;
  spdlog::info("fdi-service '{}' on domain {} (participant id {} requested): {} group(s), deadline {} ms, heartbeat {} ms",
               cfg.name, domain, domain_.requested_participant_id(), cfg.groups.size(), cfg.deadline_ms, cfg.heartbeat_ms);
  for (const auto& g : cfg.groups)
    spdlog::info("group {}: {} mains{} + {} helper(s), {} ({}), strategy {}", g.id, g.group.h.rows(),
                 g.group.units.empty() ? std::string() : fmt::format(" ({} in {} 3-axis units)", 3 * g.group.units.size(), g.group.units.size()),
                 g.group.helper_count, config::to_string(g.quantity), config::unit_of(g.quantity),
                 g.group.isolation.plugin.empty() ? "none" : g.group.isolation.plugin);
  if (notifier_.watchdog_enabled())
    spdlog::info("systemd watchdog: fed every {} ms", notifier_.watchdog_period_ns() / 1'000'000);
  notifier_.ready(std::to_string(cfg.groups.size()) + " group(s) on domain " + std::to_string(domain));
}

ServiceApp::~ServiceApp() = default;

void ServiceApp::run() {
  std::vector<Event> batch;
  EngineOutput out;
  const std::int64_t start_ns = dds::steady_ns();
  while (!stop_.load()) {
    ingest_.drain(batch, std::chrono::milliseconds(5));
    for (const Event& e : batch) engine_.consume(e);
    const std::int64_t now = dds::steady_ns();
    out.clear();
    engine_.step(now, ingest_.counters(), out);
    publisher_.publish(out);
    for (const LogLine& l : out.logs) spdlog::log(level_of(l.level), "{}", l.text);
    notifier_.feed_watchdog(now);
    if (hang_after_ns_ >= 0 && now - start_ns >= hang_after_ns_) {
      spdlog::warn("test hook FDI_TEST_HANG_WORKER_AFTER_MS: the worker loop stalls now");
      while (!stop_.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  notifier_.stopping();
  spdlog::info("fdi-service: stopping");
}

}  // namespace fdi::service
