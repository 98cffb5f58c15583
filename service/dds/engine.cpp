#include "engine.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "fdi/plugin_host.hpp"
#include "state_store.hpp"

namespace fdi::service {

namespace {
constexpr std::int64_t kLogPeriodNs = 1'000'000'000;  // rate-limited warnings: at most once per second

void add(std::vector<LogLine>& logs, LogLevel level, std::string text) { logs.push_back({level, std::move(text)}); }
}  // namespace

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
  const auto v = g.mon->on_sample(e.channel, e.epoch, e.value, e.timestamp_ns, e.arrival_ns, e.source);
  if (v != SampleVerdict::accepted) ++g.rejected_since_log;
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
    if (g.rejected_since_log > 0 && (!g.reject_logged || now_ns - g.last_reject_log_ns >= kLogPeriodNs)) {
      const auto& r = h.rejected;
      add(out.logs, LogLevel::warn,
          fmt::format("group {}: {} sample(s) rejected in the last second (totals: nan {}, inf {}, out_of_range {}, "
                      "duplicate {}, out_of_order {}, unknown_channel {}, conflicting {})",
                      g.cfg.id, g.rejected_since_log, r.nan, r.inf, r.out_of_range, r.duplicate, r.out_of_order,
                      r.unknown_channel, r.conflicting));
      g.rejected_since_log = 0;
      g.reject_logged = true;
      g.last_reject_log_ns = now_ns;
    }
  }
  if (counters.overrun != overrun_logged_) {
    add(out.logs, LogLevel::error,
        fmt::format("the processing thread fell {} sample(s) behind its bounded queue; the oldest were dropped",
                    counters.overrun - overrun_logged_));
    overrun_logged_ = counters.overrun;
  }
  if (const std::uint64_t n = unknown_log_.take(counters.unknown_group, now_ns, kLogPeriodNs))
    add(out.logs, LogLevel::warn,
        fmt::format("{} sample(s) for group ids this service does not run (last: '{}')", n, counters.last_unknown_group));
  if (const std::uint64_t n = undecodable_log_.take(counters.undecodable, now_ns, kLogPeriodNs))
    add(out.logs, LogLevel::warn,
        fmt::format("{} sample(s) whose payload did not decode (not the CDR of fdi::msg::Sample or UnitSample: a writer "
                    "with another IDL, or a corrupted one): dropped, counted in rejected.undecodable ({} in all)",
                    n, counters.undecodable));
}

/// Conflicting sources (two writers, different values for one epoch): a warn line at most once
/// per second while they come, an info line once no channel has reason::conflicting_sources
/// any more (AlignerConfig::conflict_hold_ns after the last one).
void Engine::log_conflicts(Group& g, const GroupHealth& h, std::int64_t now_ns, std::vector<LogLine>& logs) const {
  const std::uint64_t n = h.rejected.conflicting;
  if (n > g.conflicts_logged && (!g.conflict_reported || now_ns - g.last_conflict_log_ns >= kLogPeriodNs)) {
    const SourceConflict& c = g.mon->last_conflict();
    add(logs, LogLevel::warn,
        fmt::format("group {}: channel_id {} receives different values for the same epoch from two writers (epoch {}: "
                    "{:.9g} vs {:.9g} {}): conflicting sources; {} so far",
                    g.cfg.id, c.channel, c.epoch, c.first_value, c.other_value, config::unit_of(g.cfg.quantity), n));
    g.conflicts_logged = n;
    g.conflict_reported = true;
    g.last_conflict_log_ns = now_ns;
    return;
  }
  if (!g.conflict_reported) return;
  for (const auto& ch : h.channels)
    if (ch.reasons & reason::conflicting_sources) return;
  add(logs, LogLevel::info,
      fmt::format("group {}: conflicting sources cleared (none for {:.3g} s; {} conflicting sample(s) since start)", g.cfg.id,
                  static_cast<double>(cfg_.alignment.conflict_hold_ns) * 1e-9, n));
  g.conflict_reported = false;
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

CommandOutcome Engine::execute(const CommandRequest& cmd, EngineOutput& out) {
  const int gi = group_index(cmd.group);
  if (gi < 0) {
    std::vector<std::string> ids;
    for (const auto& g : groups_) ids.push_back(g.cfg.id);
    return {false, fmt::format("unknown group '{}' (this service runs {})", cmd.group, fmt::join(ids, ", "))};
  }
  Group& g = groups_[static_cast<std::size_t>(gi)];
  switch (cmd.kind) {
    case CommandRequest::Kind::clear_isolation: return clear(g, static_cast<std::size_t>(gi), cmd.channel, out);
    case CommandRequest::Kind::recalibrate: return recalibrate(g);
    case CommandRequest::Kind::switch_strategy: return switch_strategy(g, cmd);
  }
  return {false, "unknown command"};
}

CommandOutcome Engine::clear(Group& g, std::size_t gi, int channel, EngineOutput& out) {
  const int mains = static_cast<int>(g.cfg.group.h.rows());
  if (channel < -1 || channel >= mains)
    return {false, fmt::format("channel_id {} is out of range (group {} has main channels 0..{}, or -1 for all)", channel,
                               g.cfg.id, mains - 1)};
  const std::vector<int>& isolated = g.mon->pipeline().output().isolated;
  if (isolated.empty()) return {false, fmt::format("nothing is isolated in group {}", g.cfg.id)};
  if (channel >= 0 && std::find(isolated.begin(), isolated.end(), channel) == isolated.end())
    return {false, fmt::format("channel_id {} is not isolated in group {} (isolated: {})", channel, g.cfg.id, fmt::join(isolated, ", "))};
  std::vector<std::string> names;
  for (int c : isolated)
    if (channel < 0 || c == channel)
      names.push_back(c < mains ? fmt::format("sensor {} (channel_id {})", c + 1, c) : std::string("the helper"));
  g.mon->clear_isolation(channel);
  g.restored = std::min(g.restored, g.mon->pipeline().output().isolated.size());
  std::string strategy_note;
  if (g.factory) {
    try {  // its internal state goes with the isolation it led to
      g.mon->replace_strategy(g.factory());
      g.calibration_published = false;
      strategy_note = fmt::format("; strategy {} re-created", g.mon->last_health().strategy);
    } catch (const PluginError& e) {
      strategy_note = fmt::format("; strategy reset (re-creating it failed: {})", e.what());
    }
  }
  note_isolations(g, gi, out);
  return {true, fmt::format("released {}{}; back in the estimate once its filter is warm", fmt::join(names, ", "), strategy_note)};
}

CommandOutcome Engine::recalibrate(Group& g) {
  CalibrationReport probe;
  if (!g.factory || !g.mon->calibration(probe))
    return {false, fmt::format("group {}'s strategy {} does not calibrate (it reports no calibration)", g.cfg.id,
                               g.factory ? g.mon->last_health().strategy : std::string("(none)"))};
  try {
    g.mon->replace_strategy(g.factory());
  } catch (const PluginError& e) {
    return {false, fmt::format("re-creating strategy failed, the running one stays: {}", e.what())};
  }
  g.calibration_published = false;  // "calibration none -> calibrating" again
  return {true, fmt::format("strategy {} re-created: calibration restarts", g.mon->last_health().strategy)};
}

CommandOutcome Engine::switch_strategy(Group& g, const CommandRequest& cmd) {
  const std::string running = g.factory ? g.mon->last_health().strategy : std::string("(none)");
  const std::string diff = describe_difference(signature_of(g.cfg.group), signature_of(cmd.switch_to));
  if (!diff.empty())
    return {false, fmt::format("{} describes other hardware than group {}: {}; strategy {} still running", cmd.switch_file, g.cfg.id,
                               diff, running)};
  if (cmd.switch_to.isolation.plugin.empty())
    return {false, fmt::format("{} names no isolation plugin; strategy {} still running", cmd.switch_file, running)};
  StrategyFactory factory;
  std::unique_ptr<IsolationStrategy> strategy;
  try {  // loaded and initialised beside the running one, which stays if this fails
    factory = make_strategy_factory(cmd.switch_to);
    strategy = factory();
  } catch (const PluginError& e) {
    return {false, fmt::format("strategy {} still running: {}", running, e.what())};  // first: the reply's reason is bounded
  }
  g.mon->replace_strategy(std::move(strategy));
  g.factory = std::move(factory);
  g.cfg.group.isolation = cmd.switch_to.isolation;
  g.calibration_published = false;
  return {true, fmt::format("strategy {} -> {} (from {}); isolations kept", running, g.mon->last_health().strategy, cmd.switch_file)};
}

/// Asks the group's strategy for its calibration report; it goes out on a change of state and
/// at most once per second otherwise (a strategy that does not calibrate reports nothing).
void Engine::poll_calibration(Group& g, std::size_t gi, std::uint64_t newest_epoch, std::int64_t now_ns, EngineOutput& out) const {
  if (!g.mon->calibration(g.calibration)) return;
  const bool changed = !g.calibration_published || g.calibration.state != g.calibration_state;
  if (!changed && now_ns - g.last_calibration_ns < kLogPeriodNs) return;
  if (changed) {
    add(out.logs, LogLevel::info,
        fmt::format("group {}: calibration {} -> {} (epoch {})", g.cfg.id,
                    g.calibration_published ? to_string(g.calibration_state) : "none", to_string(g.calibration.state),
                    g.calibration.k >= 0 ? static_cast<std::uint64_t>(g.calibration.k) : newest_epoch));
    if (g.calibration.state == CalibrationState::tracking &&
        (!g.calibration_published || g.calibration_state == CalibrationState::calibrating))
      log_calibration(g, out.logs);
  }
  out.calibration.push_back({gi, g.calibration});
  g.calibration_published = true;
  g.calibration_state = g.calibration.state;
  g.last_calibration_ns = now_ns;
}

/// The estimates of a completed calibration, value ± sigma in the unit each name gives: one
/// line per unit (its own estimates, then each axis's), one for the group-wide ones, one per
/// channel outside the units.
void Engine::log_calibration(const Group& g, std::vector<LogLine>& logs) const {
  const GroupModel& model = g.cfg.group;
  struct Items {
    std::vector<std::string> own;                        // about the unit (or the group) as a whole
    std::map<int, std::vector<std::string>> channels;    // about one of its channels
  };
  std::map<int, Items> by_unit;  // unit index, or -1: the group and channels outside the units
  for (const CalibrationEntry& e : g.calibration.entries) {
    int unit = e.unit;
    if (unit < 0 && e.channel >= 0 && static_cast<std::size_t>(e.channel) < model.channel_unit.size())
      unit = model.channel_unit[static_cast<std::size_t>(e.channel)];
    Items& items = by_unit[unit];
    std::string text = fmt::format("{} {:.4g} ± {:.2g}", e.name, e.value + 0.0, e.sigma + 0.0);  // + 0.0: no "-0"
    if (e.channel >= 0) items.channels[e.channel].push_back(std::move(text));
    else items.own.push_back(std::move(text));
  }
  auto channel_text = [&](int c, const std::vector<std::string>& items) {
    const bool axis = c >= 0 && static_cast<std::size_t>(c) < model.channel_axis.size() && model.channel_axis[static_cast<std::size_t>(c)] >= 0;
    return fmt::format("{} (channel_id {}): {}", axis ? std::string(1, "xyz"[model.channel_axis[static_cast<std::size_t>(c)]]) : channel_name(model, c),
                       c, fmt::join(items, ", "));
  };
  for (const auto& [unit, items] : by_unit) {
    if (unit < 0) {
      if (!items.own.empty()) add(logs, LogLevel::info, fmt::format("group {}: calibrated the group: {}", g.cfg.id, fmt::join(items.own, ", ")));
      for (const auto& [c, list] : items.channels)
        add(logs, LogLevel::info, fmt::format("group {}: calibrated {}", g.cfg.id, channel_text(c, list)));
      continue;
    }
    std::vector<std::string> parts;
    if (!items.own.empty()) parts.push_back(fmt::format("{}", fmt::join(items.own, ", ")));
    for (const auto& [c, list] : items.channels) parts.push_back(channel_text(c, list));
    const std::string name = static_cast<std::size_t>(unit) < model.units.size() ? model.units[static_cast<std::size_t>(unit)].name : "?";
    add(logs, LogLevel::info, fmt::format("group {}: calibrated unit {} (unit_id {}): {}", g.cfg.id, name, unit, fmt::join(parts, "; ")));
  }
}

/// One line per change, against the previously published state (the monitor keeps it).
void Engine::log_changes(const Group& g, const GroupHealth& h, std::vector<LogLine>& logs) const {
  const PublishedState& was = g.mon->previous_published();
  const std::string& id = g.cfg.id;
  if (!was.valid) {
    add(logs, LogLevel::info, fmt::format("group {}: {} (waiting for samples)", id, to_string(h.state)));
  } else if (h.state != was.state) {
    if (h.state == GroupState::fault_detected)
      add(logs, LogLevel::warn,
          fmt::format("group {}: {} -> {} (statistic {:.3g} > threshold {:.3g} {}, epoch {})", id, to_string(was.state),
                      to_string(h.state), h.statistic, h.threshold, config::unit_of(g.cfg.quantity), h.detection_epoch));
    else
      add(logs, LogLevel::info, fmt::format("group {}: {} -> {} (epoch {})", id, to_string(was.state), to_string(h.state), h.last_epoch));
  }
  // a new isolation (not one restored at start, nor the rest of a set after a clear)
  if (h.isolated_channels.size() > std::max(was.isolations, g.restored) && !h.isolated_channels.empty()) {
    const int c = h.isolated_channels.back();
    if (c >= static_cast<int>(g.cfg.group.h.rows()))
      add(logs, LogLevel::warn, fmt::format("group {}: the helper was found faulty; no main isolated", id));
    else
      add(logs, LogLevel::warn,
          fmt::format("group {}: isolated sensor {} (channel_id {}{}) by {}, {:.2f} s after detection; estimating with "
                      "the rest (GDOP {:.3f})",
                      id, c + 1, c, g.cfg.group.units.empty() ? std::string() : ", " + channel_name(g.cfg.group, c), h.strategy,
                      h.isolation_delay_s, h.gdop));
    if (h.fault.channel >= 0)
      add(logs, LogLevel::info,
          fmt::format("group {}: fault estimate: {} in channel_id {} from epoch {}, size {:.4g}, slope {:.4g} per s", id,
                      to_string(h.fault.kind), h.fault.channel, h.fault.onset_k, h.fault.magnitude, h.fault.slope_per_s));
  }
  if (was.valid) {
    for (std::size_t c = 0; c < h.channels.size() && c < was.channels.size(); ++c) {
      if (h.channels[c].state != was.channels[c])
        add(logs, LogLevel::info,
            fmt::format("group {}: channel_id {} {} -> {} (reasons 0x{:x})", id, c, to_string(was.channels[c]),
                        to_string(h.channels[c].state), h.channels[c].reasons));
      else if (c < was.lost_reasons.size() && (h.channels[c].reasons & reason::lost_bits) != was.lost_reasons[c])
        add(logs, LogLevel::info,
            fmt::format("group {}: channel_id {} {}, now reasons 0x{:x}", id, c, to_string(h.channels[c].state), h.channels[c].reasons));
    }
  }
  if (h.strategy_disabled && !h.strategy_error.empty() && (!was.valid || h.state != was.state))
    add(logs, LogLevel::error, fmt::format("group {}: isolation strategy disabled: {}", id, h.strategy_error));
}

}  // namespace fdi::service
