#include "fdi/runtime/unit_retimer.hpp"

#include <cmath>
#include <limits>

#include "fdi/model/error.hpp"

namespace fdi {

namespace {

/// floor(a / b) for b > 0, also for negative a (C++ division truncates towards zero).
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if (a % b != 0 && a < 0) --q;
  return q;
}

/// a - b for a > b, exact even where the signed difference would overflow.
std::uint64_t positive_difference(std::int64_t a, std::int64_t b) {
  return static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b);
}

}  // namespace

std::int64_t grid_period_ns(double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw ModelError("grid period: the rate must be positive and finite");
  const double p = std::round(1e9 / rate_hz);
  if (p > 1e18) throw ModelError("grid period: the rate is too low");
  return p < 1.0 ? 1 : static_cast<std::int64_t>(p);
}

UnitRetimer::UnitRetimer(int channels, RetimerConfig config) : channels_(channels), cfg_(config) {
  if (channels_ < 1) throw ModelError("unit retimer: a unit needs at least one channel");
  if (cfg_.period_ns < 1) throw ModelError("unit retimer: period_ns must be >= 1");
  if (cfg_.max_gap_ns < 1) throw ModelError("unit retimer: max_gap_ns must be >= 1");
  if (cfg_.future_tolerance_ns < 0) throw ModelError("unit retimer: future_tolerance_ns must be >= 0");
  if (cfg_.max_gap_ns / cfg_.period_ns > 1'000'000)
    throw ModelError("unit retimer: max_gap_ns spans more than 1e6 epochs of period_ns");
  const auto most = static_cast<std::size_t>(cfg_.max_gap_ns / cfg_.period_ns + 2);
  last_values_.assign(static_cast<std::size_t>(channels_), 0.0);
  out_epochs_.resize(most);
  out_values_.resize(most * static_cast<std::size_t>(channels_));
}

std::int64_t UnitRetimer::epoch_at_or_before(std::int64_t t_ns) const { return floor_div(t_ns, cfg_.period_ns); }

void UnitRetimer::emit(std::int64_t k, const double* v) {
  const auto i = static_cast<std::size_t>(produced_);
  out_epochs_[i] = k;
  for (int c = 0; c < channels_; ++c) out_values_[i * static_cast<std::size_t>(channels_) + static_cast<std::size_t>(c)] = v[c];
  ++produced_;
  ++counters_.epochs;
}

void UnitRetimer::reset() {
  started_ = false;  // next_epoch_ stays: an epoch is never produced twice
  produced_ = 0;
}

SampleVerdict UnitRetimer::push(std::int64_t stamp_ns, const double* values, std::int64_t arrival_ns) {
  produced_ = 0;
  // Values first, then the stamp: a NaN row at a repeated stamp (as an Xsens DOT writes one) is
  // counted as what it carries.
  bool inf = false;
  for (int c = 0; c < channels_; ++c) {
    if (std::isnan(values[c])) {
      ++counters_.nan;
      return SampleVerdict::nan;
    }
    if (std::isinf(values[c])) inf = true;
  }
  if (inf) {
    ++counters_.inf;
    return SampleVerdict::inf;
  }
  if (started_ && stamp_ns == last_stamp_ns_) {
    ++counters_.repeated;
    return SampleVerdict::duplicate;
  }
  if (started_ && stamp_ns < last_stamp_ns_) {
    ++counters_.backward;
    return SampleVerdict::out_of_order;
  }
  if (stamp_ns > arrival_ns &&
      positive_difference(stamp_ns, arrival_ns) > static_cast<std::uint64_t>(cfg_.future_tolerance_ns)) {
    ++counters_.future;
    return SampleVerdict::out_of_order;
  }

  const std::int64_t k_last = epoch_at_or_before(stamp_ns);  // t_k <= stamp_ns
  const bool on_grid = epoch_time_ns(k_last) == stamp_ns;
  const bool fresh = !started_ || positive_difference(stamp_ns, last_stamp_ns_) > static_cast<std::uint64_t>(cfg_.max_gap_ns);
  if (fresh) {
    // Nothing to interpolate from: only an epoch exactly at the stamp. A gap's epochs are absent.
    if (started_ && k_last >= next_epoch_) counters_.gap_epochs += static_cast<long>(k_last - next_epoch_ + (on_grid ? 0 : 1));
    if (on_grid && (!ever_started_ || k_last >= next_epoch_)) emit(k_last, values);
  } else {
    // Every epoch in (last, stamp]: between the two samples that bracket it.
    const auto span = static_cast<double>(stamp_ns - last_stamp_ns_);  // <= max_gap_ns: no overflow
    for (std::int64_t k = next_epoch_; k <= k_last; ++k) {
      const std::int64_t t = epoch_time_ns(k);
      if (t == stamp_ns) {
        emit(k, values);
        continue;
      }
      const double f = static_cast<double>(t - last_stamp_ns_) / span;
      const auto i = static_cast<std::size_t>(produced_);
      for (int c = 0; c < channels_; ++c) {
        const double a = last_values_[static_cast<std::size_t>(c)];
        out_values_[i * static_cast<std::size_t>(channels_) + static_cast<std::size_t>(c)] = a + (values[c] - a) * f;
      }
      out_epochs_[i] = k;
      ++produced_;
      ++counters_.epochs;
    }
  }
  if (!ever_started_ || k_last + 1 > next_epoch_) next_epoch_ = k_last + 1;
  started_ = true;
  ever_started_ = true;
  last_stamp_ns_ = stamp_ns;
  for (int c = 0; c < channels_; ++c) last_values_[static_cast<std::size_t>(c)] = values[c];
  ++counters_.accepted;
  return SampleVerdict::accepted;
}

}  // namespace fdi
