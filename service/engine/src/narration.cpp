// The engine's narration: the log lines a step produces (changes of state, isolations, fault
// estimates, calibrations, conflicting sources, rejected samples, the ingest's counts). Lines
// about growing counts go through NarratedCount, the one rate rule.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "fdi/service/engine.hpp"

namespace fdi::service {

namespace {
void add(std::vector<LogLine>& logs, LogLevel level, std::string text) { logs.push_back({level, std::move(text)}); }
}  // namespace

/// Rejected samples: a warn line with the totals per category, at most once per period.
void Engine::log_rejected(Group& g, const GroupHealth& h, std::int64_t now_ns, std::vector<LogLine>& logs) const {
  const std::uint64_t n = g.rejected_log.take(g.rejected, now_ns);
  if (n == 0) return;
  std::string totals;
#define FDI_REJECT_TOTAL(name) totals += fmt::format("{}" #name " {}", totals.empty() ? "" : ", ", h.rejected.name);
  FDI_SAMPLE_REJECT_CATEGORIES(FDI_REJECT_TOTAL)
#undef FDI_REJECT_TOTAL
  add(logs, LogLevel::warn, fmt::format("group {}: {} sample(s) rejected in the last second (totals: {})", g.cfg.id, n, totals));
}

/// What the ingest counted, service-wide: queue overruns (every one), unknown groups and
/// undecodable payloads (rate-limited).
void Engine::log_ingest(const IngestCounters& counters, std::int64_t now_ns, std::vector<LogLine>& logs) {
  if (counters.overrun != overrun_logged_) {
    add(logs, LogLevel::error,
        fmt::format("the processing thread fell {} sample(s) behind its bounded queue; the oldest were dropped",
                    counters.overrun - overrun_logged_));
    overrun_logged_ = counters.overrun;
  }
  if (const std::uint64_t n = unknown_log_.take(counters.unknown_group, now_ns))
    add(logs, LogLevel::warn,
        fmt::format("{} sample(s) for group ids this service does not run (last: '{}')", n, counters.last_unknown_group));
  if (const std::uint64_t n = undecodable_log_.take(counters.undecodable, now_ns))
    add(logs, LogLevel::warn,
        fmt::format("{} sample(s) whose payload did not decode (not the CDR of fdi::msg::Sample or UnitSample: a writer "
                    "with another IDL, or a corrupted one): dropped, counted in rejected.undecodable ({} in all)",
                    n, counters.undecodable));
}

/// Conflicting sources (two writers, different values for one epoch): a warn line at most once
/// per second while they come, an info line once no channel has reason::conflicting_sources
/// any more (AlignerConfig::conflict_hold_ns after the last one).
void Engine::log_conflicts(Group& g, const GroupHealth& h, std::int64_t now_ns, std::vector<LogLine>& logs) const {
  const std::uint64_t n = h.rejected.conflicting;
  if (g.conflict_log.take(n, now_ns) > 0) {
    const SourceConflict& c = g.mon->last_conflict();
    add(logs, LogLevel::warn,
        fmt::format("group {}: channel_id {} receives different values for the same epoch from two writers (epoch {}: "
                    "{:.9g} vs {:.9g} {}): conflicting sources; {} so far",
                    g.cfg.id, c.channel, c.epoch, c.first_value, c.other_value, config::unit_of(g.cfg.quantity), n));
    return;
  }
  if (!g.conflict_log.reported()) return;
  for (const auto& ch : h.channels)
    if (ch.reasons & reason::conflicting_sources) return;
  add(logs, LogLevel::info,
      fmt::format("group {}: conflicting sources cleared (none for {:.3g} s; {} conflicting sample(s) since start)", g.cfg.id,
                  static_cast<double>(cfg_.alignment.conflict_hold_ns) * 1e-9, n));
  g.conflict_log.rearm();
}

/// A calibration's change of state; the estimates too when it completes.
void Engine::log_calibration_state(const Group& g, std::uint64_t newest_epoch, std::vector<LogLine>& logs) const {
  add(logs, LogLevel::info,
      fmt::format("group {}: calibration {} -> {} (epoch {})", g.cfg.id,
                  g.calibration_published ? to_string(g.calibration_state) : "none", to_string(g.calibration.state),
                  g.calibration.k >= 0 ? static_cast<std::uint64_t>(g.calibration.k) : newest_epoch));
  if (g.calibration.state == CalibrationState::tracking &&
      (!g.calibration_published || g.calibration_state == CalibrationState::calibrating))
    log_calibration(g, logs);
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
