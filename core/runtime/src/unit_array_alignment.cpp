// UnitArrayMonitor: the time offsets between units (estimate_offsets) and the samples at the
// aligned epoch (aligned, aligned_at, aligned_samples); the history helpers (ordered, low_passed).
#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/runtime/unit_array.hpp"
#include "unit_array_detail.hpp"

namespace fdi {

namespace unit_array_detail {

/// x at fractional position t (samples) of a sequence, linear interpolation; NaN outside.
double at_fraction(const std::vector<double>& x, double t) {
  const double fl = std::floor(t);
  const auto i = static_cast<long>(fl);
  if (i < 0 || i + 1 >= static_cast<long>(x.size())) return kNaN;
  const double f = t - fl;
  const double a = x[static_cast<std::size_t>(i)];
  if (f == 0.0) return a;
  return (1.0 - f) * a + f * x[static_cast<std::size_t>(i + 1)];
}

// The healthy history in time order: the last `count` epochs, per channel.
std::vector<std::vector<double>> ordered(const std::vector<std::vector<double>>& hist, long hist_count, long count) {
  std::vector<std::vector<double>> x(hist.size());
  const long len = static_cast<long>(hist.front().size());
  for (std::size_t c = 0; c < hist.size(); ++c) {
    x[c].resize(static_cast<std::size_t>(count));
    for (long i = 0; i < count; ++i) {
      const long idx = (hist_count - count + i) % len;
      x[c][static_cast<std::size_t>(i)] = hist[c][static_cast<std::size_t>(idx)];
    }
  }
  return x;
}

// A centred (2 half + 1)-sample mean of each channel's history; NaN spreads (a gap stays a gap).
std::vector<std::vector<double>> low_passed(const std::vector<std::vector<double>>& raw, long count, long half) {
  std::vector<std::vector<double>> x(raw.size(), std::vector<double>(static_cast<std::size_t>(count), std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t c = 0; c < raw.size(); ++c)
    for (long t = half; t + half < count; ++t) {
      double s = 0.0;
      for (long i = t - half; i <= t + half; ++i) s += raw[c][static_cast<std::size_t>(i)];
      x[c][static_cast<std::size_t>(t)] = s / static_cast<double>(2 * half + 1);
    }
  return x;
}

}  // namespace unit_array_detail

using unit_array_detail::at_fraction;
using unit_array_detail::kNaN;
using unit_array_detail::kOffsetStep;
using unit_array_detail::low_passed;
using unit_array_detail::masked_pinv;

double UnitArrayMonitor::aligned(int c) const {
  const double back = back_[static_cast<std::size_t>(group_[static_cast<std::size_t>(c)])];
  const double fl = std::floor(back);
  const int i0 = static_cast<int>(fl);
  const double f = back - fl;
  const auto& ring = ring_[static_cast<std::size_t>(c)];
  const double a = ring[static_cast<std::size_t>((head_ - i0 + 2 * ring_len_) % ring_len_)];
  if (f == 0.0) return a;
  const double b = ring[static_cast<std::size_t>((head_ - i0 - 1 + 2 * ring_len_) % ring_len_)];
  return (1.0 - f) * a + f * b;
}

std::uint64_t UnitArrayMonitor::aligned_samples() {
  std::uint64_t mask = 0;
  for (int c = 0; c < n_; ++c) {
    const auto u = static_cast<std::size_t>(c);
    const double v = isolated_[u] ? kNaN : aligned(c);
    if (std::isfinite(v)) {
      y_[u] = v - bias_[u];
      mask |= std::uint64_t{1} << c;
    } else {
      y_[u] = 0.0;
    }
  }
  return mask;
}

namespace {

using History = std::vector<std::vector<double>>;

/// The reference unit's body rate at each epoch of a history, at its own (estimated) time;
/// ok[t] = 0 where one of its channels has no sample.
struct ReferenceRate {
  std::vector<Eigen::Vector3d> w;
  std::vector<std::uint8_t> ok;
};

ReferenceRate reference_rate(const History& x, const std::vector<int>& mem, const Eigen::MatrixXd& pinv, double ref_off,
                             long count, int n) {
  ReferenceRate r;
  r.w.assign(static_cast<std::size_t>(count), Eigen::Vector3d::Zero());
  r.ok.assign(static_cast<std::size_t>(count), 1);
  for (long t = 0; t < count; ++t) {
    Eigen::VectorXd m = Eigen::VectorXd::Zero(n);
    for (int c : mem) {
      const double v = at_fraction(x[static_cast<std::size_t>(c)], static_cast<double>(t) - ref_off);
      if (!std::isfinite(v)) r.ok[static_cast<std::size_t>(t)] = 0;
      m(c) = std::isfinite(v) ? v : 0.0;
    }
    r.w[static_cast<std::size_t>(t)] = pinv * m;
  }
  return r;
}

/// A group's disagreement with the reference after removing each channel's mean (its bias),
/// per sample and summed over the group's channels, for a trial offset l.
double offset_cost(const History& x, const ReferenceRate& ref, const MatrixX3& h, const std::vector<int>& mem, long count,
                   long margin, double l, long* used) {
  double total = 0.0;
  long n_used = 0;
  for (int c : mem) {
    double s1 = 0.0, s2 = 0.0;
    long n = 0;
    for (long t = margin; t < count - margin; ++t) {
      if (!ref.ok[static_cast<std::size_t>(t)]) continue;
      const double v = at_fraction(x[static_cast<std::size_t>(c)], static_cast<double>(t) - l);
      if (!std::isfinite(v)) continue;
      const double d = v - h.row(c).dot(ref.w[static_cast<std::size_t>(t)]);
      s1 += d;
      s2 += d * d;
      ++n;
    }
    if (n < 2) return std::numeric_limits<double>::infinity();
    total += s2 / static_cast<double>(n) - (s1 / static_cast<double>(n)) * (s1 / static_cast<double>(n));
    n_used = n;
  }
  if (used) *used = n_used;
  return total;
}

struct OffsetFit {
  bool found = false;
  double offset = 0.0;  // samples
  double sigma = 0.0;
};

/// A group's time offset against the reference: whole samples over the range (or +-1 around
/// the current offset when re-estimating), then quarter samples around the best, then a parabola.
OffsetFit fit_offset(const History& x, const ReferenceRate& ref, const MatrixX3& h, const std::vector<int>& mem, long count,
                     double lmax, bool refine_only, double current) {
  const long margin = static_cast<long>(std::ceil(lmax)) + 2;
  auto cost = [&](double l, long* used) { return offset_cost(x, ref, h, mem, count, margin, l, used); };
  double best_l = refine_only ? current : 0.0, best_c = std::numeric_limits<double>::infinity();
  auto search = [&](double centre, double span, double step) {
    for (double l = centre - span; l <= centre + span + 1e-9; l += step) {
      if (std::abs(l) > lmax + 1e-9) continue;
      const double cst = cost(l, nullptr);
      if (cst < best_c) {
        best_c = cst;
        best_l = l;
      }
    }
  };
  if (!refine_only) search(0.0, std::floor(lmax), 1.0);
  search(best_l, refine_only ? 1.0 : 0.75, kOffsetStep);
  OffsetFit fit;
  if (!std::isfinite(best_c)) return fit;
  long used = 0;
  const double cm = cost(best_l - kOffsetStep, nullptr), c0 = cost(best_l, &used), cp = cost(best_l + kOffsetStep, nullptr);
  double l_hat = best_l, sigma = lmax;
  const double a = (cm - 2.0 * c0 + cp) / (2.0 * kOffsetStep * kOffsetStep);  // cost ~ c0 + a (l - l*)^2
  if (std::isfinite(a) && a > 0) {
    l_hat = best_l + std::clamp(kOffsetStep * (cm - cp) / (2.0 * (cm - 2.0 * c0 + cp)), -kOffsetStep, kOffsetStep);
    // the shift's least-squares variance: residual power over (samples x curvature); the
    // samples are not independent (vibration is band-limited), so this is a lower bound
    sigma = std::sqrt(std::max(c0, 0.0) / (a * static_cast<double>(std::max(used, 1L))));
  }
  fit.found = true;
  fit.offset = l_hat;
  fit.sigma = sigma;
  return fit;
}

}  // namespace

void UnitArrayMonitor::estimate_offsets(const std::vector<std::vector<double>>& raw, long count, bool refine_only) {
  // Low-pass both sides first (a centred 9-sample mean): linear interpolation averages two
  // noisy samples, so at fractional shifts the raw cost drops by the noise it smooths away and
  // the estimate is pulled towards half samples; the timing lives in the manoeuvres (< 10 Hz).
  const auto x = low_passed(raw, count, 4);
  // the reference: the first unit's body-frame rate (a group with channels spanning 3 dimensions)
  int ref = -1;
  for (int g = 0; g < groups_ && ref < 0; ++g)
    if (group_unit_[static_cast<std::size_t>(g)] >= 0 && members_[static_cast<std::size_t>(g)].size() >= 3) ref = g;
  if (ref < 0) return;  // single-axis sensors only: no time alignment
  std::uint64_t ref_mask = 0;
  for (int c : members_[static_cast<std::size_t>(ref)]) ref_mask |= std::uint64_t{1} << c;
  bool ok = false;
  const Eigen::MatrixXd pinv = masked_pinv(h_, ref_mask, ok);
  if (!ok) return;
  const ReferenceRate rr = reference_rate(x, members_[static_cast<std::size_t>(ref)], pinv,
                                          offset_[static_cast<std::size_t>(ref)], count, n_);
  const double lmax = s_.max_time_offset_s * rate_hz_;
  for (int g = 0; g < groups_; ++g) {
    if (g == ref) continue;
    const OffsetFit fit = fit_offset(x, rr, h_, members_[static_cast<std::size_t>(g)], count, lmax, refine_only,
                                     offset_[static_cast<std::size_t>(g)]);
    if (!fit.found) continue;
    if (refine_only) {
      // a re-estimate moves the offset halfway: one noisy window does not jump it
      if (fit.sigma < 0.5) offset_[static_cast<std::size_t>(g)] = 0.5 * (offset_[static_cast<std::size_t>(g)] + fit.offset);
    } else {
      offset_[static_cast<std::size_t>(g)] = fit.offset;
    }
    offset_sigma_[static_cast<std::size_t>(g)] = fit.sigma;
  }
  const double lo = *std::min_element(offset_.begin(), offset_.end());
  for (int g = 0; g < groups_; ++g)
    back_[static_cast<std::size_t>(g)] = std::min(static_cast<double>(max_back_), offset_[static_cast<std::size_t>(g)] - lo);
  delay_ = -lo;
}

bool UnitArrayMonitor::aligned_at(const std::vector<std::vector<double>>& x, long t, bool debias, Eigen::VectorXd& m) const {
  bool fine = true;
  for (int c = 0; c < n_; ++c) {
    const auto u = static_cast<std::size_t>(c);
    const double v = at_fraction(x[u], static_cast<double>(t) - offset_[static_cast<std::size_t>(group_[u])]);
    fine = fine && std::isfinite(v);
    m(c) = std::isfinite(v) ? v - (debias ? bias_[u] : 0.0) : 0.0;
  }
  return fine;
}

}  // namespace fdi
