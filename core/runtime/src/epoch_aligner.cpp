#include "fdi/runtime/epoch_aligner.hpp"

#include <cmath>

#include "fdi/model/error.hpp"

namespace fdi {

const char* to_string(SampleVerdict v) {
  switch (v) {
    case SampleVerdict::accepted: return "accepted";
#define FDI_VERDICT_NAME(name) \
  case SampleVerdict::name:    \
    return #name;
    FDI_SAMPLE_REJECT_CATEGORIES(FDI_VERDICT_NAME)
#undef FDI_VERDICT_NAME
  }
  return "unknown";
}

EpochAligner::EpochAligner(std::vector<double> range_per_channel, AlignerConfig config)
    : range_(std::move(range_per_channel)), cfg_(config), chan_(range_.size()) {
  if (range_.empty()) throw ModelError("epoch aligner: a group needs at least one channel");
  if (cfg_.buffer_epochs < 1) throw ModelError("epoch aligner: buffer_epochs must be >= 1");
  if (cfg_.timeout_ns < 0 || cfg_.stale_ns <= 0) throw ModelError("epoch aligner: timeouts must be positive");
}

EpochAligner::Slot& EpochAligner::slot_for(std::uint64_t epoch, std::int64_t arrival_ns) {
  auto it = slots_.find(epoch);
  if (it != slots_.end()) return it->second;
  Slot s;
  s.values.assign(range_.size(), 0.0);
  s.present.assign(range_.size(), 0);
  s.settled.assign(range_.size(), 0);
  s.first_arrival_ns = arrival_ns;
  return slots_.emplace(epoch, std::move(s)).first->second;
}

SampleVerdict EpochAligner::push(int channel, std::uint64_t epoch, double value, std::int64_t timestamp_ns,
                                 std::int64_t arrival_ns) {
  if (channel < 0 || channel >= channels()) return SampleVerdict::unknown_channel;
  const auto c = static_cast<std::size_t>(channel);
  // A stream that went silent on every channel and comes back restarts the epoch count.
  if (started_ && all_stale(arrival_ns)) {
    slots_.clear();
    started_ = false;
    resync_pending_ = true;
    for (auto& ch : chan_) ch.seen = false;
    stream_started_ = false;
  }
  if (!stream_started_) {
    stream_started_ = true;
    stream_start_ns_ = arrival_ns;
  }
  const bool bad_value = !std::isfinite(value) || std::abs(value) > range_[c];
  SampleVerdict verdict = SampleVerdict::accepted;
  if (std::isnan(value)) verdict = SampleVerdict::nan;
  else if (std::isinf(value)) verdict = SampleVerdict::inf;
  else if (bad_value) verdict = SampleVerdict::out_of_range;
  // Epoch checks come first for order problems: a late or repeated epoch is a wire problem.
  const Channel& ch = chan_[c];
  if (started_ && epoch < next_epoch_)
    return ch.seen && epoch == ch.last_epoch ? SampleVerdict::duplicate : SampleVerdict::out_of_order;
  const std::uint64_t base = started_ ? next_epoch_ : (slots_.empty() ? epoch : slots_.begin()->first);
  if (epoch > base && epoch - base > static_cast<std::uint64_t>(cfg_.max_ahead_epochs))
    return SampleVerdict::out_of_order;
  auto it = slots_.find(epoch);
  if (it != slots_.end() && it->second.settled[c])
    return it->second.present[c] ? SampleVerdict::duplicate : verdict;
  Slot& s = slot_for(epoch, arrival_ns);
  s.settled[c] = 1;  // a rejected value settles the slot too: no waiting for what will not come
  if (verdict != SampleVerdict::accepted) return verdict;
  s.values[c] = value;
  s.present[c] = 1;
  if (timestamp_ns > s.newest_timestamp_ns) s.newest_timestamp_ns = timestamp_ns;
  Channel& w = chan_[c];
  w.seen = true;
  w.last_epoch = epoch;
  w.last_arrival_ns = arrival_ns;
  w.marked_stale = false;
  return SampleVerdict::accepted;
}

bool EpochAligner::stale(int channel, std::int64_t now_ns) const {
  const Channel& ch = chan_[static_cast<std::size_t>(channel)];
  return !ch.seen || ch.marked_stale || now_ns - ch.last_arrival_ns > cfg_.stale_ns;
}

bool EpochAligner::all_stale(std::int64_t now_ns) const {
  for (int c = 0; c < channels(); ++c)
    if (!stale(c, now_ns)) return false;
  return true;
}

void EpochAligner::mark_stale(int channel, std::int64_t /*now_ns*/) {
  if (channel < 0 || channel >= channels()) return;
  chan_[static_cast<std::size_t>(channel)].marked_stale = true;
}

bool EpochAligner::complete(const Slot& s, std::int64_t now_ns) const {
  // A channel not heard from yet is waited for during the stream's first stale period
  // (channels start at slightly different times), then treated as stale like any other.
  const bool grace = now_ns - stream_start_ns_ <= cfg_.stale_ns;
  for (int c = 0; c < channels(); ++c) {
    const auto u = static_cast<std::size_t>(c);
    if (s.settled[u]) continue;
    if (!chan_[u].seen ? grace : !stale(c, now_ns)) return false;
  }
  return true;
}

bool EpochAligner::pop(AlignedEpoch& out, std::int64_t now_ns) {
  if (slots_.empty()) return false;
  auto it = slots_.begin();
  Slot& s = it->second;
  const bool done = complete(s, now_ns);
  const bool timed_out = now_ns - s.first_arrival_ns >= cfg_.timeout_ns;
  const bool overflow = slots_.size() > static_cast<std::size_t>(cfg_.buffer_epochs);
  if (!done && !timed_out && !overflow) return false;
  out.epoch = it->first;
  out.values = std::move(s.values);  // the slot is erased below
  out.present = std::move(s.present);
  out.newest_timestamp_ns = s.newest_timestamp_ns;
  out.complete = true;
  for (auto p : out.present) out.complete = out.complete && p;
  out.resynced = resync_pending_;
  resync_pending_ = false;
  started_ = true;
  next_epoch_ = it->first + 1;
  slots_.erase(it);
  return true;
}

}  // namespace fdi
