#pragma once
// The one rate rule of the service's log lines about growing counts (rejected samples,
// conflicting sources, samples of unknown groups, undecodable payloads): a line at once when the
// count first grows, then at most one per period while it keeps growing. No clock: now_ns
// comes in.
#include <cstdint>

namespace fdi::service {

/// The period of the rate-limited lines [ns].
inline constexpr std::int64_t kLogPeriodNs = 1'000'000'000;

class NarratedCount {
 public:
  /// How much `total` grew since the last line, if a line is due at now_ns (it is then taken:
  /// the caller writes it), else 0. A total that went down (a restarted count) starts afresh.
  std::uint64_t take(std::uint64_t total, std::int64_t now_ns, std::int64_t period_ns = kLogPeriodNs) {
    if (total < told_) told_ = total;
    if (total == told_ || (reported_ && now_ns - last_ns_ < period_ns)) return 0;
    const std::uint64_t grown = total - told_;
    told_ = total;
    reported_ = true;
    last_ns_ = now_ns;
    return grown;
  }
  /// A line went out since the start or the last rearm().
  bool reported() const { return reported_; }
  /// The next growth is told at once (after an all-clear line).
  void rearm() { reported_ = false; }

 private:
  std::uint64_t told_ = 0;  // the total at the last line
  bool reported_ = false;
  std::int64_t last_ns_ = 0;
};

}  // namespace fdi::service
