// UnitArrayMonitor: the recovered rate, each channel's leave-one-unit-out residual, and the
// detection statistics on it (the residual integrated over the windows, the power of its
// sample-to-sample changes).
#include <algorithm>
#include <cmath>

#include "fdi/runtime/unit_array.hpp"

namespace fdi {

// Least squares on the calibrated samples at the aligned epoch (y_): the rate handed on.
Eigen::Vector3d UnitArrayMonitor::recover(const Estimators& est) {
  const Eigen::Map<const Eigen::VectorXd> y(y_.data(), n_);
  const Eigen::Vector3d w = est.all * y;
  out_.has_estimate = est.all_ok;
  out_.estimate_deg_s = w;
  return w;
}

void UnitArrayMonitor::residuals(const Estimators& est, std::uint64_t mask) {
  const Eigen::Map<const Eigen::VectorXd> y(y_.data(), n_);
  for (int g = 0; g < groups_; ++g) {
    const bool can = est.can[static_cast<std::size_t>(g)] != 0;
    const Eigen::Vector3d wo = can ? Eigen::Vector3d(est.others[static_cast<std::size_t>(g)] * y) : Eigen::Vector3d::Zero();
    for (int c : members_[static_cast<std::size_t>(g)]) {
      const auto u = static_cast<std::size_t>(c);
      r_[u] = can && ((mask >> c) & 1U) ? y_[u] - h_.row(c).dot(wo) : 0.0;
    }
  }
}

// Integrated residuals (deg) and their windows: each channel's score (the largest integral over
// its threshold), and per window the sum of the squared full-window integrals (pooled).
void UnitArrayMonitor::integrate_residuals(double* pooled, std::size_t nw) {
  cum_head_ = (cum_head_ + 1) % cum_len_;
  ++cum_count_;
  for (int c = 0; c < n_; ++c) {
    const auto u = static_cast<std::size_t>(c);
    integral_[u] += r_[u] * dt_s_;
    cum_[u][static_cast<std::size_t>(cum_head_)] = integral_[u];
    double best = 0.0;
    for (std::size_t i = 0; i < nw; ++i) {
      const long wn = std::min<long>(window_n_[i], cum_count_);
      const double past = cum_count_ > window_n_[i] ? cum_[u][static_cast<std::size_t>((cum_head_ - window_n_[i] + cum_len_) % cum_len_)] : 0.0;
      const double d = integral_[u] - past;
      if (wn == window_n_[i]) pooled[i] += d * d;
      best = std::max(best, std::abs(d) / thresholds_deg_[i]);
    }
    score_[u] = isolated_[u] ? 0.0 : best;
  }
}

// Residual power against the channel's own healthy power (noise added to one channel or unit).
void UnitArrayMonitor::score_noise() {
  sq_head_ = (sq_head_ + 1) % noise_n_window_;
  ++sq_count_;
  for (int c = 0; c < n_; ++c) {
    const auto u = static_cast<std::size_t>(c);
    // sample-to-sample changes of the residual: added noise shows in them, a step or a ramp
    // (whose size also spills into the other units' residuals) hardly does
    const double d = r_[u] - last_r_[u];
    last_r_[u] = r_[u];
    const double r2 = d * d;
    sq_sum_[u] += r2 - sq_[u][static_cast<std::size_t>(sq_head_)];
    sq_[u][static_cast<std::size_t>(sq_head_)] = r2;
  }
  if (sq_count_ >= noise_n_window_) {
    for (int c = 0; c < n_; ++c) {
      const auto u = static_cast<std::size_t>(c);
      const double expected = std::max(diff_var_[u], 1e-12) * static_cast<double>(noise_n_window_);
      if (!isolated_[u]) score_[u] = std::max(score_[u], sq_sum_[u] / expected / s_.noise_ratio);
    }
  }
}

}  // namespace fdi
