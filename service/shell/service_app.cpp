#include "service_app.hpp"

#include <spdlog/spdlog.h>

#include <fmt/ranges.h>

#include <algorithm>
#include <cstdlib>
#include <optional>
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
  for (const auto& g : cfg.groups) layouts.push_back(unit_layout_of(g.group));
  return layouts;
}

/// Per group, how its samples come in (timing, ROS 2 IMU topics).
std::vector<GroupInput> inputs_of(const config::ServiceConfig& cfg) {
  std::vector<GroupInput> inputs;
  for (const auto& g : cfg.groups)
    inputs.push_back({g.stamped, g.quantity == config::Quantity::angular_rate, g.ros2_imu_topics, g.ros2_imu_reliable});
  return inputs;
}

/// The state directory: the config's state_dir (or --state-dir, which main puts there), else
/// systemd's $STATE_DIRECTORY (StateDirectory=; the first of a colon-separated list), else "".
std::string state_dir_of(const config::ServiceConfig& cfg) {
  if (!cfg.state_dir.empty()) return cfg.state_dir;
  if (const char* d = std::getenv("STATE_DIRECTORY"); d && *d) {
    const std::string all = d;
    return all.substr(0, all.find(':'));
  }
  return {};
}


/// The Prometheus endpoint, if the config asks for one (throws std::runtime_error when it cannot
/// listen: before any DDS entity exists, so that a failing instance never joins the domain).
std::unique_ptr<Metrics> make_metrics(const config::ServiceConfig& cfg) {
  if (cfg.metrics_listen.empty()) return nullptr;
  auto m = std::make_unique<Metrics>(cfg.metrics_listen, cfg);
  spdlog::info("metrics: Prometheus endpoint on http://{}:{}/metrics", cfg.metrics_listen.substr(0, cfg.metrics_listen.rfind(':')), m->port());
  return m;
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
      isolations_(StateStore(state_dir_of(engine_.config()), engine_.config().name), engine_.config()),
      restored_(isolations_.restore(engine_, dds::wall_ns())),
      metrics_(make_metrics(engine_.config())),
      domain_id_(domain),
      shell_(std::make_unique<Shell>(engine_.config(), domain, dds::steady_ns())) {
  // Test hook (tests/integration/systemd_notify.sh): the worker loop stalls after this many
  // ms, as a hung worker would, so that the watchdog's silence can be checked. Not for use.
  if (const char* h = std::getenv("FDI_TEST_HANG_WORKER_AFTER_MS"); h && *h)
    hang_after_ns_ = std::strtoll(h, nullptr, 10) * 1'000'000;
  spdlog::info("fdi-service '{}' on domain {} (participant id {} requested): {} group(s), deadline {} ms, heartbeat {} ms",
               cfg.name, domain, shell_->domain.requested_participant_id(), cfg.groups.size(), cfg.deadline_ms, cfg.heartbeat_ms);
  if (cfg.ownership_strength > 0)
    spdlog::info("hot standby: ownership strength {}; outputs held for {} ms after start and after a stall",
                 cfg.ownership_strength, cfg.takeover_warmup_ms);
  for (const auto& g : cfg.groups)
    spdlog::info("group {}: {} mains{} + {} helper(s), {} ({}), strategy {}", g.id, g.group.h.rows(),
                 g.group.units.empty() ? std::string() : fmt::format(" ({} in {} 3-axis units)", 3 * g.group.units.size(), g.group.units.size()),
                 g.group.helper_count, config::to_string(g.quantity), config::unit_of(g.quantity),
                 g.group.isolation.plugin.empty() ? "none" : g.group.isolation.plugin);
  if (notifier_.watchdog_enabled())
    spdlog::info("systemd watchdog: fed every {} ms", notifier_.watchdog_period_ns() / 1'000'000);
  notifier_.ready(std::to_string(cfg.groups.size()) + " group(s) on domain " + std::to_string(domain));
}

ServiceApp::Shell::Shell(const config::ServiceConfig& cfg, int domain_id, std::int64_t start_ns)
    : domain(domain_id, cfg.name, cfg.security, dds::service_participant_lease_ms(cfg.security.enabled())),
      lease_ns(static_cast<std::int64_t>(domain.announced_lease_ms()) * 1'000'000),
      publisher(domain, cfg),
      standby(domain, cfg, publisher.arbitration_writer(), start_ns),
      commands(domain, cfg.name),
      ingest(domain, ids_of(cfg), sample_qos(cfg), units_of(cfg), cfg.group_filter, inputs_of(cfg)) {}

ServiceApp::~ServiceApp() = default;

void ServiceApp::rejoin(std::int64_t stalled_ns) {
  const std::int64_t lease_ms = shell_->lease_ns / 1'000'000;
  // Its peers dropped this participant after its lease, while it kept them (their leases are
  // longer, and it was not running to time them out). Fast DDS 2.9.1 does not always match such
  // a pair again when it resumes (docs/service.md, "Hot standby"). A new participant is a new
  // peer to every one of them: discovery starts afresh on both sides.
  spdlog::warn("{}", dds::rejoin_text(stalled_ns, lease_ms));
  carried_ = counters();
  shell_.reset();  // the old participant leaves (Ingest first: its listener stops)
  try {
    shell_ = std::make_unique<Shell>(engine_.config(), domain_id_, dds::steady_ns());
  } catch (const std::exception& e) {
    spdlog::critical("joining the domain again failed: {}; stopping", e.what());
    throw;
  }
  engine_.republish_health();  // the new health writer has the current state at once
  spdlog::info("joined domain {} again (participant id {} requested)", domain_id_, shell_->domain.requested_participant_id());
}

void ServiceApp::run_commands(EngineOutput& out) {
  shell_->commands.drain(command_batch_);
  if (command_batch_.empty()) return;
  std::vector<CommandOutcome> outcomes;
  for (const ReceivedCommand& rc : command_batch_) {
    const auto& c = rc.command;
    CommandRequest req;
    CommandOutcome o = decode_command(c, shell_->domain.secured(), engine_.config(), req);
    if (o.accepted) o = engine_.execute(req, out);
    std::string what = fmt::format("{} group {}", dds::to_string(c.kind()), c.group_id().c_str());
    if (c.kind() == fdi::msg::CLEAR_ISOLATION) what += fmt::format(" channel_id {}", c.channel_id());
    if (c.kind() == fdi::msg::SWITCH_STRATEGY) what += fmt::format(" '{}'", c.argument().c_str());
    spdlog::log(o.accepted ? spdlog::level::info : spdlog::level::warn, "command {} from {}: {}: {}: {}", c.request_id().c_str(),
                sender_text(rc.sender), what, o.accepted ? "ACCEPTED" : "REFUSED", o.reason);
    outcomes.push_back(std::move(o));
  }
  isolations_.persist(out, dds::wall_ns());  // a released isolation is on disk before the reply says it is done
  out.isolations.clear();
  for (std::size_t i = 0; i < command_batch_.size(); ++i) shell_->commands.reply(command_batch_[i], outcomes[i]);
}

void ServiceApp::run() {
  std::vector<Event> batch;
  EngineOutput out;
  const std::int64_t start_ns = dds::steady_ns();
  while (!stop_.load()) {
    shell_->ingest.drain(batch, std::chrono::milliseconds(5));
    for (const Event& e : batch) engine_.consume(e);
    if (const std::int64_t stalled_ns = stall_clock_.take_stall_past(shell_->lease_ns / 1'000'000)) rejoin(stalled_ns);
    Shell& sh = *shell_;
    const std::int64_t now = dds::steady_ns();
    out.clear();
    run_commands(out);
    sh.standby.poll(now, engine_, out, sh.publisher.health_reader_joined());
    const IngestCounters totals = counters();
    engine_.step(now, totals, out);
    isolations_.persist(out, dds::wall_ns());  // on disk before health says so: a SIGKILL after it cannot lose the isolation
    if (sh.standby.holding(dds::steady_ns(), out.logs)) out.drop_outputs();  // hot standby: warming up, another instance serves
    sh.publisher.publish(out, now, [&](std::size_t gi) { return sh.standby.owner(gi); });  // owner(): false while held
    if (metrics_) {
      metrics_->update(batch, out, totals, engine_);
      for (std::size_t gi = 0; gi < engine_.groups(); ++gi) metrics_->set_owner(gi, sh.standby.owner(gi));
    }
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
