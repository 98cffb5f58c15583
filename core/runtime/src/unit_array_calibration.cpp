// UnitArrayMonitor: the calibration on the first healthy data (biases, noise, the windows'
// thresholds, scale and misalignment), and their tracking while healthy (bias, noise, the
// windows' spread, the time offsets re-estimated every retime_s).
#include <algorithm>
#include <cmath>
#include <utility>

#include "fdi/runtime/unit_array.hpp"
#include "unit_array_detail.hpp"

namespace fdi {

using unit_array_detail::low_passed;
using unit_array_detail::masked_pinv;
using unit_array_detail::ordered;

void UnitArrayMonitor::finish_calibration(long /*k*/) {
  const long count = std::min(calib_n_, hist_count_);
  const auto x = ordered(hist_, hist_count_, count);
  estimate_offsets(x, count, false);
  // biases: the mean least-squares residual of the aligned samples; noise: the leave-one-unit-out
  // residual per sample, and the integrated residual's spread over each window
  std::uint64_t all = 0;
  for (int c = 0; c < n_; ++c) all |= std::uint64_t{1} << c;
  const Estimators& est = estimators(all);
  const long margin = max_back_ + 2;
  const History e_hist = lsq_residuals(x, count, est, margin);
  const auto samples = static_cast<long>(e_hist.front().size());
  if (samples < 10) {  // hardly a complete epoch (gaps everywhere): calibrate on the next stretch
    hist_count_ = 0;
    return;
  }
  calibrate_biases(e_hist, samples);
  const History r_hist = loo_residuals(x, count, est, margin);
  calibrate_noise(r_hist, samples);
  calibrate_windows(r_hist);
  estimate_scale(x, count);
  calibrated_ = true;
  since_retime_ = 0;
  reset_statistics();
}

// The least-squares residual of every channel, at each aligned epoch of the history.
UnitArrayMonitor::History UnitArrayMonitor::lsq_residuals(const History& x, long count, const Estimators& est,
                                                          long margin) const {
  History e_hist(static_cast<std::size_t>(n_));
  Eigen::VectorXd m(n_);
  for (long t = margin; t < count; ++t) {
    if (!aligned_at(x, t, false, m)) continue;
    const Eigen::Vector3d w = est.all * m;
    for (int c = 0; c < n_; ++c) e_hist[static_cast<std::size_t>(c)].push_back(m(c) - h_.row(c).dot(w));
  }
  return e_hist;
}

void UnitArrayMonitor::calibrate_biases(const History& e_hist, long samples) {
  const long block = std::max(1L, std::lround(rate_hz_));  // 1 s blocks for the bias uncertainty
  for (int c = 0; c < n_; ++c) {
    const auto& e = e_hist[static_cast<std::size_t>(c)];
    double s = 0.0;
    for (double v : e) s += v;
    bias_[static_cast<std::size_t>(c)] = s / static_cast<double>(samples);
    // uncertainty from the spread of 1 s block means (the samples are correlated in time)
    std::vector<double> means;
    for (long b0 = 0; b0 + block <= samples; b0 += block) {
      double bs = 0.0;
      for (long i = b0; i < b0 + block; ++i) bs += e[static_cast<std::size_t>(i)];
      means.push_back(bs / static_cast<double>(block));
    }
    double var = 0.0;
    for (double v : means) var += (v - bias_[static_cast<std::size_t>(c)]) * (v - bias_[static_cast<std::size_t>(c)]);
    const auto nb = static_cast<double>(means.size());
    bias_var_[static_cast<std::size_t>(c)] = nb > 1 ? var / (nb - 1) / nb : 0.0;
  }
}

// The leave-one-unit-out residuals of the debiased aligned samples.
UnitArrayMonitor::History UnitArrayMonitor::loo_residuals(const History& x, long count, const Estimators& est,
                                                          long margin) const {
  History r_hist(static_cast<std::size_t>(n_));
  Eigen::VectorXd m(n_);
  for (long t = margin; t < count; ++t) {
    if (!aligned_at(x, t, true, m)) continue;
    for (int g = 0; g < groups_; ++g) {
      const Eigen::Vector3d wo = est.others[static_cast<std::size_t>(g)] * m;
      for (int c : members_[static_cast<std::size_t>(g)]) r_hist[static_cast<std::size_t>(c)].push_back(m(c) - h_.row(c).dot(wo));
    }
  }
  return r_hist;
}

void UnitArrayMonitor::calibrate_noise(const History& r_hist, long samples) {
  for (int c = 0; c < n_; ++c) {
    double s2 = 0.0;
    for (double v : r_hist[static_cast<std::size_t>(c)]) s2 += v * v;
    noise_var_[static_cast<std::size_t>(c)] = s2 / static_cast<double>(std::max<std::size_t>(1, r_hist[static_cast<std::size_t>(c)].size()));
    double d2 = 0.0;
    const auto& rh = r_hist[static_cast<std::size_t>(c)];
    for (std::size_t t = 1; t < rh.size(); ++t) d2 += (rh[t] - rh[t - 1]) * (rh[t] - rh[t - 1]);
    diff_var_[static_cast<std::size_t>(c)] = d2 / static_cast<double>(std::max<std::size_t>(1, rh.size() - 1));
  }
  noise_n_ = samples;
}

void UnitArrayMonitor::calibrate_windows(const History& r_hist) {
  for (std::size_t i = 0; i < window_n_.size(); ++i) {
    const long wn = window_n_[i];
    double s2 = 0.0;
    long terms = 0;
    for (int c = 0; c < n_; ++c) {
      const auto& r = r_hist[static_cast<std::size_t>(c)];
      double run = 0.0;
      std::vector<double> cum(r.size() + 1, 0.0);
      for (std::size_t t = 0; t < r.size(); ++t) cum[t + 1] = (run += r[t] * dt_s_);
      for (std::size_t t = static_cast<std::size_t>(wn); t < cum.size(); ++t) {
        const double d = cum[t] - cum[t - static_cast<std::size_t>(wn)];
        s2 += d * d;
        ++terms;
      }
    }
    // (a window longer than the calibration data starts at the tolerance and is tracked later)
    window_var_[i] = terms > 0 ? s2 / static_cast<double>(terms) : 0.0;
    thresholds_deg_[i] = std::max(s_.integral_tolerance, z_ * std::sqrt(window_var_[i]));
  }
}

void UnitArrayMonitor::estimate_scale(const std::vector<std::vector<double>>& raw, long count) {
  // per unit: the others' estimate w^(-u) ~ M_u (R_u y_u) + c over the data, least squares;
  // M_u - I holds the relative scale errors (diagonal) and misalignment (antisymmetric part).
  // Both sides low-passed first (a 0.2 s mean): the vibration in the regressor y_u would
  // otherwise bias M_u towards 0 (errors in variables: -60 % "scale errors" seen in hover)
  const long half = std::max(1L, std::lround(0.1 * rate_hz_));
  const auto x = low_passed(raw, count, half);
  std::size_t unit_slot = 0;
  const long margin = max_back_ + 2 + half;
  for (int g = 0; g < groups_; ++g) {
    if (group_unit_[static_cast<std::size_t>(g)] < 0) continue;
    const std::size_t slot = unit_slot++;
    if (members_[static_cast<std::size_t>(g)].size() != 3) continue;
    estimate_unit_scale(x, count, g, slot, margin);
  }
}

void UnitArrayMonitor::estimate_unit_scale(const History& x, long count, int g, std::size_t slot, long margin) {
  const auto& mem = members_[static_cast<std::size_t>(g)];
  std::uint64_t all = 0, own = 0;
  for (int c = 0; c < n_; ++c) all |= std::uint64_t{1} << c;
  for (int c : mem) own |= std::uint64_t{1} << c;
  bool ok_o = false, ok_u = false;
  const Eigen::MatrixXd po = masked_pinv(h_, all & ~own, ok_o), pu = masked_pinv(h_, own, ok_u);
  if (!ok_o || !ok_u) return;
  Eigen::Matrix4d xtx = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> xty = Eigen::Matrix<double, 4, 3>::Zero();
  std::vector<std::pair<Eigen::Vector4d, Eigen::Vector3d>> rows;
  for (long t = margin; t < count - margin; ++t) {
    Eigen::VectorXd m(n_);
    if (!aligned_at(x, t, true, m)) continue;
    const Eigen::Vector3d wu = pu * m, wo = po * m;
    Eigen::Vector4d xr;
    xr << wu, 1.0;
    xtx += xr * xr.transpose();
    xty += xr * wo.transpose();
    rows.emplace_back(xr, wo);
  }
  if (rows.size() < 20 || std::abs(xtx.determinant()) < 1e-12) return;
  const Eigen::Matrix4d inv = xtx.inverse();
  const Eigen::Matrix<double, 4, 3> b = inv * xty;  // wo^T = xr^T b
  double ss = 0.0;
  for (const auto& [xr, wo] : rows) ss += (wo.transpose() - xr.transpose() * b).squaredNorm();
  const double res_var = ss / (3.0 * static_cast<double>(rows.size()) - 12.0);
  const Eigen::Matrix3d m = b.topRows<3>().transpose();  // wo = M wu + c
  for (int a = 0; a < 3; ++a) {
    scale_[3 * slot + static_cast<std::size_t>(a)] = m(a, a) - 1.0;
    scale_sigma_[3 * slot + static_cast<std::size_t>(a)] = std::sqrt(std::max(0.0, res_var * inv(a, a)));
  }
  const Eigen::Vector3d skew(0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1)));
  misalign_[slot] = skew.norm();
  misalign_sigma_[slot] = std::sqrt(std::max(0.0, res_var * (inv(0, 0) + inv(1, 1) + inv(2, 2)) / 6.0));
}

void UnitArrayMonitor::track_noise(std::uint64_t mask, const Eigen::Vector3d& w, double gain) {
  // healthy: biases follow the least-squares residual, noise the leave-one-out residual
  for (int c = 0; c < n_; ++c) {
    const auto u = static_cast<std::size_t>(c);
    if (!((mask >> c) & 1U)) continue;
    bias_[u] += gain * (y_[u] - h_.row(c).dot(w));
    noise_var_[u] += gain * (r_[u] * r_[u] - noise_var_[u]);
    const double d = r_[u] - last_r_[u];
    diff_var_[u] += gain * (d * d - diff_var_[u]);
  }
}

void UnitArrayMonitor::track_windows(const double* pooled, std::size_t nw, std::uint64_t mask, double gain) {
  for (std::size_t i = 0; i < nw; ++i) {
    if (cum_count_ < window_n_[i]) continue;
    window_var_[i] += gain * (pooled[i] / static_cast<double>(std::max(1, __builtin_popcountll(mask))) - window_var_[i]);
    thresholds_deg_[i] = std::max(s_.integral_tolerance, z_ * std::sqrt(window_var_[i]));
  }
}

void UnitArrayMonitor::retime_if_due() {
  if (++since_retime_ >= retime_n_ && hist_count_ >= retime_n_) {
    const auto x = ordered(hist_, hist_count_, retime_n_);
    estimate_offsets(x, retime_n_, true);
    estimate_scale(x, retime_n_);
    since_retime_ = 0;
  }
}

}  // namespace fdi
