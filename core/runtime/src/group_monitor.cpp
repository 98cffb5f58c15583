#include "fdi/runtime/group_monitor.hpp"

#include <cmath>
#include <limits>

namespace fdi {

const char* to_string(GroupState s) {
  switch (s) {
    case GroupState::nominal: return "NOMINAL";
    case GroupState::fault_detected: return "FAULT_DETECTED";
    case GroupState::isolated: return "ISOLATED";
    case GroupState::degraded: return "DEGRADED";
    case GroupState::stale: return "STALE";
  }
  return "UNKNOWN";
}

const char* to_string(ChannelState s) {
  switch (s) {
    case ChannelState::ok: return "OK";
    case ChannelState::suspect: return "SUSPECT";
    case ChannelState::isolated: return "ISOLATED";
    case ChannelState::stale: return "STALE";
  }
  return "UNKNOWN";
}

namespace {

std::vector<double> ranges_of(const GroupModel& g) {
  std::vector<double> r;
  for (const auto& s : g.sensors) r.push_back(s.range_deg_s);
  for (int i = 0; i < g.helper_count; ++i) r.push_back(g.helper_spec.range_deg_s);
  return r;
}

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();

std::uint32_t reason_of(SampleVerdict v) {
  switch (v) {
    case SampleVerdict::nan: return reason::nan;
    case SampleVerdict::inf: return reason::inf;
    case SampleVerdict::out_of_range: return reason::out_of_range;
    case SampleVerdict::duplicate: return reason::duplicate;
    case SampleVerdict::out_of_order: return reason::out_of_order;
    case SampleVerdict::conflicting: return reason::conflicting_sources;
    default: return 0;
  }
}

}  // namespace

GroupMonitor::GroupMonitor(std::string id, const GroupModel& group, std::unique_ptr<IsolationStrategy> strategy,
                           AlignerConfig aligner)
    : id_(std::move(id)),
      group_(group),
      n_main_(static_cast<int>(group.h.rows())),
      aligner_(ranges_of(group), aligner),
      pipeline_(group, [&] {
        strategy_name_ = strategy ? strategy->name() : std::string();
        return std::move(strategy);
      }()),
      cfg_(aligner),
      sources_(aligner_.channels(), aligner.buffer_epochs) {
  const auto n = static_cast<std::size_t>(aligner_.channels());
  health_.channels.assign(n, ChannelHealth{});
  health_.threshold = group_.tau_deg_s;
  health_.strategy = strategy_name_;
  last_reject_reason_.assign(n, 0);
  last_reject_ns_.assign(n, 0);
  lost_reason_.assign(n, 0);
  last_conflict_ns_.assign(n, kNever);
  main_raw_.assign(static_cast<std::size_t>(n_main_), 0.0);
  helper_raw_.assign(static_cast<std::size_t>(group_.helper_count), 0.0);
}

std::vector<int> GroupMonitor::restore_isolations(const std::vector<int>& channels) {
  std::vector<int> done;
  for (int c : channels)
    if (pipeline_.restore_isolation(c)) done.push_back(c);
  return done;
}

int GroupMonitor::clear_isolation(int c) {
  const int n = pipeline_.clear_isolation(c);
  if (n > 0) {
    detection_open_ = false;
    health_.fault = FaultEstimate{};
    health_.isolation_delay_s = -1.0;
  }
  return n;
}

void GroupMonitor::replace_strategy(std::unique_ptr<IsolationStrategy> strategy) {
  strategy_name_ = strategy ? strategy->name() : std::string();
  health_.strategy = strategy_name_;
  pipeline_.replace_strategy(std::move(strategy));
  detection_open_ = false;
}

std::vector<int> GroupMonitor::isolated_mains() const {
  std::vector<int> out;
  for (int c : pipeline_.output().isolated)
    if (c < n_main_) out.push_back(c);
  return out;
}

std::uint64_t* RejectCounters::of(SampleVerdict v) {
  switch (v) {
    case SampleVerdict::accepted: return nullptr;
#define FDI_REJECT_COUNTER(name) \
  case SampleVerdict::name:      \
    return &name;
    FDI_SAMPLE_REJECT_CATEGORIES(FDI_REJECT_COUNTER)
#undef FDI_REJECT_COUNTER
  }
  return nullptr;
}

std::uint64_t RejectCounters::of(SampleVerdict v) const {
  switch (v) {
    case SampleVerdict::accepted: return 0;
#define FDI_REJECT_COUNT(name) \
  case SampleVerdict::name:    \
    return name;
    FDI_SAMPLE_REJECT_CATEGORIES(FDI_REJECT_COUNT)
#undef FDI_REJECT_COUNT
  }
  return 0;
}

std::uint64_t RejectCounters::total() const {
  std::uint64_t n = 0;
  for (SampleVerdict v : kRejectVerdicts) n += of(v);
  return n;
}

void GroupMonitor::count(int channel, SampleVerdict v, std::int64_t now_ns) {
  std::uint64_t* counter = health_.rejected.of(v);
  if (counter == nullptr) return;  // accepted
  ++*counter;
  if (v == SampleVerdict::unknown_channel) return;  // no channel to blame
  const auto c = static_cast<std::size_t>(channel);
  ++health_.channels[c].rejected;
  last_reject_reason_[c] = reason_of(v);
  last_reject_ns_[c] = now_ns;
}

SampleVerdict GroupMonitor::on_sample(int channel, std::uint64_t epoch, double value, std::int64_t timestamp_ns,
                                      std::int64_t now_ns, std::uint64_t source) {
  SampleVerdict v = aligner_.push(channel, epoch, value, timestamp_ns, now_ns);
  if (v == SampleVerdict::accepted) {
    sources_.record(channel, epoch, value, source);
  } else if (v == SampleVerdict::duplicate || v == SampleVerdict::out_of_order) {
    // a second writer of the channel: its samples come second for the same epochs (a forger
    // ahead of the stream makes the genuine ones late: out_of_order to the aligner)
    double first = 0.0;
    if (sources_.conflicts(channel, epoch, value, source, first)) {
      v = SampleVerdict::conflicting;
      last_conflict_ns_[static_cast<std::size_t>(channel)] = now_ns;
      last_conflict_ = {channel, epoch, first, value};
    }
  }
  count(channel, v, now_ns);
  if (v == SampleVerdict::accepted) lost_reason_[static_cast<std::size_t>(channel)] = 0;
  return v;
}

const UnitRetimer* GroupMonitor::retimer(int unit) const {
  if (unit < 0 || static_cast<std::size_t>(unit) >= retimers_.size()) return nullptr;
  return retimers_[static_cast<std::size_t>(unit)].get();
}

SampleVerdict GroupMonitor::on_unit_stamped(int unit, const double* values3, std::int64_t stamp_ns,
                                            std::int64_t stamp_clock_now_ns, std::int64_t now_ns, std::uint64_t source) {
  if (unit < 0 || static_cast<std::size_t>(unit) >= group_.units.size()) {
    count(-1, SampleVerdict::unknown_channel, now_ns);
    return SampleVerdict::unknown_channel;
  }
  const auto u = static_cast<std::size_t>(unit);
  const int first = group_.units[u].first_channel;
  if (retimers_.size() < group_.units.size()) retimers_.resize(group_.units.size());
  if (!retimers_[u]) {
    RetimerConfig rc = retimer_cfg_;
    rc.period_ns = grid_period_ns(group_.sample_rate_hz);
    retimers_[u] = std::make_unique<UnitRetimer>(3, rc);
  }
  UnitRetimer& r = *retimers_[u];
  const SampleVerdict v = r.push(stamp_ns, values3, stamp_clock_now_ns);
  if (v == SampleVerdict::nan || v == SampleVerdict::inf) {
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(values3[a])) count(first + a, std::isnan(values3[a]) ? SampleVerdict::nan : SampleVerdict::inf, now_ns);
    return v;
  }
  if (v != SampleVerdict::accepted) {
    for (int a = 0; a < 3; ++a) count(first + a, v, now_ns);
    return v;
  }
  for (int i = 0; i < r.produced(); ++i) {
    const std::int64_t k = r.epoch(i);
    if (k < 0) continue;  // before the Unix epoch: not a time base this service takes
    const double* val = r.values(i);
    for (int a = 0; a < 3; ++a)
      on_sample(first + a, static_cast<std::uint64_t>(k), val[a], r.epoch_time_ns(k), now_ns, source);
  }
  return v;
}

void GroupMonitor::on_channel_lost(int channel, std::uint32_t why, std::int64_t now_ns) {
  if (channel < 0 || channel >= aligner_.channels()) return;
  aligner_.mark_stale(channel, now_ns);
  lost_reason_[static_cast<std::size_t>(channel)] |= why;
}

int GroupMonitor::process(std::int64_t now_ns, std::vector<RecoveredEstimate>& out) {
  int produced = 0;
  while (aligner_.pop(scratch_, now_ns)) {
    if (scratch_.resynced) pipeline_.restart_filters();
    if (!scratch_.complete) ++health_.rejected.incomplete_epochs;
    for (int i = 0; i < n_main_; ++i) main_raw_[static_cast<std::size_t>(i)] = scratch_.values[static_cast<std::size_t>(i)];
    for (int i = 0; i < group_.helper_count; ++i)
      helper_raw_[static_cast<std::size_t>(i)] = scratch_.values[static_cast<std::size_t>(n_main_ + i)];
    const long k = static_cast<long>(scratch_.epoch);
    const PipelineOutput& o = pipeline_.step(k, main_raw_.data(), helper_raw_.data(), scratch_.present.data());
    health_.last_epoch = scratch_.epoch;
    if (!o.ready) continue;
    if (o.detected && !detection_open_) {
      detection_open_ = true;
      detection_epoch_ = scratch_.epoch;
      health_.detection_epoch = detection_epoch_;
    }
    // the estimate follows the fault while it is open, and stays as it was at the isolation
    if ((o.detected || o.isolated_now >= 0) && o.isolation.fault.channel >= 0 &&
        o.isolation.fault.kind != FaultClass::none) {
      FaultEstimate& f = health_.fault;
      f = o.isolation.fault;
      if (f.onset_k < 0) f.onset_k = 0;
      const double since_s = static_cast<double>(k - f.onset_k) * group_.dt_s();
      health_.fault_onset_timestamp_ns = scratch_.newest_timestamp_ns - static_cast<std::int64_t>(std::llround(since_s * 1e9));
    }
    if (o.isolated_now >= 0 && o.isolated_now < n_main_) {
      health_.isolation_delay_s = static_cast<double>(scratch_.epoch - detection_epoch_) * group_.dt_s();
      detection_open_ = false;
    }
    RecoveredEstimate e;
    e.epoch = static_cast<std::uint64_t>(o.filtered_k < 0 ? 0 : o.filtered_k);
    e.input_epoch = scratch_.epoch;
    e.source_timestamp_ns = scratch_.newest_timestamp_ns;
    e.estimate = o.estimate_deg_s;
    e.used_mask = o.used_mask;
    e.gdop = o.gdop;
    e.covariance_deg2_s2 = o.estimate_cov_deg2_s2;
    out.push_back(e);
    ++produced;
  }
  if (produced > 0) {
    const GroupState s = health(now_ns).state;
    for (int i = 0; i < produced; ++i) out[out.size() - 1 - static_cast<std::size_t>(i)].state = s;
  }
  return produced;
}

const GroupHealth& GroupMonitor::health(std::int64_t now_ns) {
  const PipelineOutput& o = pipeline_.output();
  GroupHealth& h = health_;
  h.statistic = o.statistic_deg_s;
  if (o.ready) h.threshold = o.threshold;
  h.can_detect = o.ready && o.can_detect;
  h.isolated_channels = o.isolated;
  h.isolated_channel = o.isolated.empty() ? -1 : o.isolated.back();
  h.strategy_disabled = o.strategy_disabled;
  h.strategy_error = o.strategy_error;
  h.gdop = o.gdop;
  h.helper_fault = o.isolation.helper_fault || (!o.isolated.empty() && o.isolated.back() == n_main_);
  int live_mains = 0;
  bool any_stale = false;
  bool any_member_out = false;
  for (int c = 0; c < aligner_.channels(); ++c) {
    const auto u = static_cast<std::size_t>(c);
    ChannelHealth& ch = h.channels[u];
    ch.last_epoch = aligner_.last_epoch(c);
    ch.reasons = 0;
    const bool is_helper = c >= n_main_;
    bool isolated = false;
    for (int i : o.isolated) isolated = isolated || i == c || (is_helper && i == n_main_);
    // a cluster member the strategy excluded for good (its bit cleared in the mask)
    const bool member_out = is_helper && o.isolation.members_excluded && c - n_main_ < 64 &&
                            !((o.isolation.helper_good_mask >> (c - n_main_)) & 1U);
    isolated = isolated || member_out;
    if (member_out) any_member_out = true;
    const bool stale = aligner_.stale(c, now_ns);
    const bool recent_reject = last_reject_ns_[u] != 0 && now_ns - last_reject_ns_[u] <= cfg_.stale_ns;
    if (recent_reject) ch.reasons |= last_reject_reason_[u];
    const bool conflicting = last_conflict_ns_[u] != kNever && now_ns - last_conflict_ns_[u] <= cfg_.conflict_hold_ns;
    if (conflicting) ch.reasons |= reason::conflicting_sources;
    if (stale) ch.reasons |= lost_reason_[u] ? lost_reason_[u] : reason::timeout;
    // missing from the last epoch processed, which the alignment timeout closed without it
    // (a source that died mid-epoch, a lost sample): said before the channel is stale. A
    // sample rejected on arrival leaves the epoch too, but its own reason says why.
    // (scratch_ keeps the last epoch popped: pop() leaves it alone when it has none)
    const bool missed = u < scratch_.present.size() && !scratch_.present[u];
    if (!stale && missed && !isolated && !recent_reject) ch.reasons |= reason::timeout;
    if (isolated) ch.reasons |= is_helper ? reason::helper_fault : reason::isolated;
    if (is_helper && h.helper_fault) ch.reasons |= reason::helper_fault;
    const bool accused = o.detected && o.isolation.accused == c && !isolated;
    if (accused) ch.reasons |= reason::accused;
    // filters refilling (at start-up or after a gap): also while the pipeline is not ready,
    // which is then why the group is STALE
    const bool warming = !stale && !is_helper && !isolated && !missed && !pipeline_.filter_warm(c);
    if (warming) ch.reasons |= reason::warming_up;
    if (isolated) ch.state = ChannelState::isolated;
    else if (stale) ch.state = ChannelState::stale;
    else if (accused || recent_reject || conflicting || (is_helper && h.helper_fault)) ch.state = ChannelState::suspect;
    else ch.state = ChannelState::ok;
    if (!is_helper && !isolated && !stale) ++live_mains;
    if (stale && !isolated) any_stale = true;
  }
  if (live_mains < 3 || !o.ready) h.state = GroupState::stale;
  else if (o.detected) h.state = GroupState::fault_detected;
  else if (any_stale || o.strategy_disabled || h.helper_fault || any_member_out || o.usable_mains < live_mains)
    h.state = GroupState::degraded;
  else if (!o.isolated.empty()) h.state = GroupState::isolated;
  else h.state = GroupState::nominal;
  return h;
}

namespace {
/// Whether a health report says what was published: compared field by field, so that the
/// service loop's call (every few ms) allocates nothing unless something changed.
bool says_the_same(const PublishedState& was, const GroupHealth& h) {
  if (!was.valid || h.state != was.state || h.isolated_channels.size() != was.isolations ||
      h.strategy_disabled != was.strategy_disabled || h.helper_fault != was.helper_fault ||
      h.channels.size() != was.channels.size())
    return false;
  for (std::size_t c = 0; c < h.channels.size(); ++c)
    if (h.channels[c].state != was.channels[c] || (h.channels[c].reasons & reason::lost_bits) != was.lost_reasons[c])
      return false;
  return true;
}
}  // namespace

bool GroupMonitor::changed_since_published(std::int64_t now_ns) {
  const GroupHealth& h = health(now_ns);
  if (says_the_same(published_, h)) return false;
  PublishedState now;
  now.valid = true;
  now.state = h.state;
  for (const auto& c : h.channels) {
    now.channels.push_back(c.state);
    now.lost_reasons.push_back(c.reasons & reason::lost_bits);
  }
  now.isolations = h.isolated_channels.size();
  now.strategy_disabled = h.strategy_disabled;
  now.helper_fault = h.helper_fault;
  previous_ = std::move(published_);
  published_ = std::move(now);
  return true;
}

}  // namespace fdi
