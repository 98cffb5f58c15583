#include "engine.hpp"

#include <fmt/format.h>

#include "fdi/plugin_host.hpp"

namespace fdi::service {

namespace {
constexpr std::int64_t kLogPeriodNs = 1'000'000'000;  // rate-limited warnings: at most once per second

void add(std::vector<LogLine>& logs, LogLevel level, std::string text) { logs.push_back({level, std::move(text)}); }
}  // namespace

Engine::Engine(const config::ServiceConfig& cfg) : cfg_(cfg) {
  for (const auto& g : cfg_.groups) {
    std::unique_ptr<IsolationStrategy> strategy;
    if (!g.group.isolation.plugin.empty()) strategy = make_strategy_factory(g.group)();  // throws PluginError
    Group grp;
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
  const auto v = g.mon->on_sample(e.channel, e.epoch, e.value, e.timestamp_ns, e.arrival_ns);
  if (v != SampleVerdict::accepted) ++g.rejected_since_log;
}

void Engine::step(std::int64_t now_ns, const IngestCounters& counters, EngineOutput& out) {
  const std::int64_t heartbeat_ns = cfg_.heartbeat_ms * 1'000'000;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    Group& g = groups_[gi];
    scratch_.clear();
    g.mon->process(now_ns, scratch_);
    for (const auto& e : scratch_) out.recovered.push_back({gi, e});
    const bool changed = g.mon->changed_since_published(now_ns);  // computes the health at now
    const GroupHealth& h = g.mon->last_health();
    if (changed) log_changes(g, h, out.logs);
    if (changed || !g.published || now_ns - g.last_health_ns >= heartbeat_ns) {
      out.health.push_back({gi, h, ++g.health_seq, counters.unknown_group, counters.overrun});
      g.published = true;
      g.last_health_ns = now_ns;
    }
    if (g.rejected_since_log > 0 && (!g.reject_logged || now_ns - g.last_reject_log_ns >= kLogPeriodNs)) {
      const auto& r = h.rejected;
      add(out.logs, LogLevel::warn,
          fmt::format("group {}: {} sample(s) rejected in the last second (totals: nan {}, inf {}, out_of_range {}, "
                      "duplicate {}, out_of_order {}, unknown_channel {})",
                      g.cfg.id, g.rejected_since_log, r.nan, r.inf, r.out_of_range, r.duplicate, r.out_of_order,
                      r.unknown_channel));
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
  if (counters.unknown_group != unknown_logged_ && (!unknown_ever_logged_ || now_ns - last_unknown_log_ns_ >= kLogPeriodNs)) {
    add(out.logs, LogLevel::warn,
        fmt::format("{} sample(s) for group ids this service does not run (last: '{}')", counters.unknown_group - unknown_logged_,
                    counters.last_unknown_group));
    unknown_logged_ = counters.unknown_group;
    unknown_ever_logged_ = true;
    last_unknown_log_ns_ = now_ns;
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
  if (h.isolated_channels.size() != was.isolations && !h.isolated_channels.empty()) {
    const int c = h.isolated_channels.back();
    if (c >= static_cast<int>(g.cfg.group.h.rows()))
      add(logs, LogLevel::warn, fmt::format("group {}: the helper was found faulty; no main isolated", id));
    else
      add(logs, LogLevel::warn,
          fmt::format("group {}: isolated sensor {} (channel_id {}) by {}, {:.2f} s after detection; estimating with "
                      "the rest (GDOP {:.3f})",
                      id, c + 1, c, h.strategy, h.isolation_delay_s, h.gdop));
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
