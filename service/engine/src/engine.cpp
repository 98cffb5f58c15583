// The engine's stepping: events into the groups' monitors, every ready epoch processed, health
// on change and at the heartbeat, isolations for the shell to persist, calibration reports.
// Operator commands: engine_commands.cpp; log lines: narration.cpp.
#include "fdi/service/engine.hpp"

#include "fdi/plugin_host.hpp"

namespace fdi::service {

Engine::Engine(const config::ServiceConfig& cfg) : cfg_(cfg) {
  for (const auto& g : cfg_.groups) {
    Group grp;
    std::unique_ptr<IsolationStrategy> strategy;
    if (!g.group.isolation.plugin.empty()) {
      grp.factory = make_strategy_factory(g.group);  // throws PluginError
      strategy = grp.factory();
    }
    grp.cfg = g;
    grp.mon = std::make_unique<GroupMonitor>(g.id, g.group, std::move(strategy), cfg_.alignment);
    RetimerConfig rc;
    rc.max_gap_ns = g.max_gap_ms * 1'000'000;
    rc.future_tolerance_ns = g.future_tolerance_ms * 1'000'000;
    grp.mon->set_retimer_config(rc);
    groups_.push_back(std::move(grp));
  }
}

int Engine::group_index(const std::string& id) const {
  for (std::size_t i = 0; i < groups_.size(); ++i)
    if (groups_[i].cfg.id == id) return static_cast<int>(i);
  return -1;
}

void Engine::consume(const Event& e) {
  if (e.group < 0 || static_cast<std::size_t>(e.group) >= groups_.size()) return;
  Group& g = groups_[static_cast<std::size_t>(e.group)];
  if (e.kind == Event::Kind::lost) {
    g.mon->on_channel_lost(e.channel, e.reason, e.arrival_ns);
    return;
  }
  const auto v = e.kind == Event::Kind::unit_sample
                     ? g.mon->on_unit_stamped(e.channel, e.unit_values.data(), e.timestamp_ns, e.stamp_clock_ns, e.arrival_ns, e.source)
                     : g.mon->on_sample(e.channel, e.epoch, e.value, e.timestamp_ns, e.arrival_ns, e.source);
  if (v != SampleVerdict::accepted) ++g.rejected;
}

void Engine::step(std::int64_t now_ns, const IngestCounters& counters, EngineOutput& out) {
  const std::int64_t heartbeat_ns = cfg_.heartbeat_ms * 1'000'000;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    Group& g = groups_[gi];
    scratch_.clear();
    g.mon->process(now_ns, scratch_);
    for (const auto& e : scratch_) out.recovered.push_back({gi, e});
    if (g.mon->pipeline().output().isolated.size() != g.isolated_seen) note_isolations(g, gi, out);
    if (!scratch_.empty()) poll_calibration(g, gi, scratch_.back().input_epoch, now_ns, out);  // the strategy moves on epochs only
    const bool changed = g.mon->changed_since_published(now_ns);  // computes the health at now
    const GroupHealth& h = g.mon->last_health();
    if (changed) log_changes(g, h, out.logs);
    log_conflicts(g, h, now_ns, out.logs);
    if (changed || !g.published || now_ns - g.last_health_ns >= heartbeat_ns) {
      out.health.push_back({gi, h, ++g.health_seq, counters.unknown_group, counters.overrun, counters.undecodable});
      g.published = true;
      g.last_health_ns = now_ns;
    }
    log_rejected(g, h, now_ns, out.logs);
  }
  log_ingest(counters, now_ns, out.logs);
}

void Engine::note_isolations(Group& g, std::size_t gi, EngineOutput& out) {
  g.isolated_seen = g.mon->pipeline().output().isolated.size();
  std::vector<int> now = g.mon->isolated_mains();
  if (now == g.isolations) return;
  g.isolations = now;
  out.isolations.push_back({gi, std::move(now)});
}

std::vector<int> Engine::restore_isolations(std::size_t gi, const std::vector<int>& channels) {
  Group& g = groups_[gi];
  std::vector<int> done = g.mon->restore_isolations(channels);
  g.isolated_seen = g.mon->pipeline().output().isolated.size();
  g.isolations = g.mon->isolated_mains();
  g.restored = g.isolated_seen;
  return done;
}

std::vector<int> Engine::adopt_isolations(std::size_t gi, const std::vector<int>& channels, EngineOutput& out) {
  Group& g = groups_[gi];
  std::vector<int> done = g.mon->restore_isolations(channels);
  if (done.empty()) return done;
  g.restored = g.mon->pipeline().output().isolated.size();
  note_isolations(g, gi, out);
  return done;
}

void Engine::republish_health() {
  for (Group& g : groups_) g.published = false;
}

/// Asks the group's strategy for its calibration report; it goes out on a change of state and
/// at most once per second otherwise (a strategy that does not calibrate reports nothing).
void Engine::poll_calibration(Group& g, std::size_t gi, std::uint64_t newest_epoch, std::int64_t now_ns, EngineOutput& out) const {
  if (!g.mon->calibration(g.calibration)) return;
  const bool changed = !g.calibration_published || g.calibration.state != g.calibration_state;
  if (!changed && now_ns - g.last_calibration_ns < kLogPeriodNs) return;
  if (changed) log_calibration_state(g, newest_epoch, out.logs);
  out.calibration.push_back({gi, g.calibration});
  g.calibration_published = true;
  g.calibration_state = g.calibration.state;
  g.last_calibration_ns = now_ns;
}

}  // namespace fdi::service
