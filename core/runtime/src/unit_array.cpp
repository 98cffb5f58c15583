#include "fdi/runtime/unit_array.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fdi {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kOffsetStep = 0.25;  // time-offset grid [samples], refined by a parabola

/// Least squares on the rows of h whose bit is set in `use` (3 x n, zero columns elsewhere);
/// `ok` = false when those rows do not span 3 dimensions.
Eigen::MatrixXd masked_pinv(const MatrixX3& h, std::uint64_t use, bool& ok) {
  const auto n = static_cast<int>(h.rows());
  std::vector<int> rows;
  for (int i = 0; i < n; ++i)
    if ((use >> i) & 1U) rows.push_back(i);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(3, n);
  ok = false;
  if (rows.size() < 3) return out;
  Eigen::MatrixXd sub(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t r = 0; r < rows.size(); ++r) sub.row(static_cast<Eigen::Index>(r)) = h.row(rows[r]);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(sub, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (sv(2) < 1e-6 * sv(0)) return out;
  const Eigen::MatrixXd pinv = svd.matrixV() * sv.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  for (std::size_t r = 0; r < rows.size(); ++r) out.col(rows[r]) = pinv.col(static_cast<Eigen::Index>(r));
  ok = true;
  return out;
}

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

}  // namespace

UnitArrayMonitor::UnitArrayMonitor(const MatrixX3& h, std::vector<int> channel_unit, double rate_hz, ArraySettings settings)
    : h_(h), n_(static_cast<int>(h.rows())), rate_hz_(rate_hz), dt_s_(1.0 / rate_hz), s_(std::move(settings)) {
  if (n_ < 4 || n_ > 64) throw std::invalid_argument("needs 4 to 64 channels");
  if (channel_unit.size() != static_cast<std::size_t>(n_)) channel_unit.assign(static_cast<std::size_t>(n_), -1);
  std::map<int, int> unit_group;
  for (int c = 0; c < n_; ++c) {
    const int u = channel_unit[static_cast<std::size_t>(c)];
    int g = -1;
    if (u >= 0) {
      auto it = unit_group.find(u);
      if (it == unit_group.end()) {
        g = groups_++;
        unit_group[u] = g;
        group_unit_.push_back(u);
        members_.emplace_back();
      } else {
        g = it->second;
      }
    } else {
      g = groups_++;
      group_unit_.push_back(-1);
      members_.emplace_back();
    }
    group_.push_back(g);
    members_[static_cast<std::size_t>(g)].push_back(c);
  }
  if (groups_ < 3) throw std::invalid_argument("isolation needs at least 3 units (or sensors) that each can be left out");
  if (!(s_.calibration_s * rate_hz_ >= 10)) throw std::invalid_argument("calibration_s gives fewer than 10 samples");
  if (s_.windows_s.empty()) throw std::invalid_argument("no test window");
  calib_n_ = std::lround(s_.calibration_s * rate_hz_);
  retime_n_ = std::max(calib_n_, std::lround(s_.retime_s * rate_hz_));
  confirm_n_ = std::max(1L, std::lround(s_.confirm_s * rate_hz_));
  release_n_ = std::max(1L, std::lround(s_.release_s * rate_hz_));
  max_back_ = static_cast<int>(std::ceil(2.0 * s_.max_time_offset_s * rate_hz_)) + 1;
  ring_len_ = max_back_ + 2;
  int longest = 1;
  for (double w : s_.windows_s) {
    const int wn = std::max(1, static_cast<int>(std::lround(w * rate_hz_)));
    window_n_.push_back(wn);
    longest = std::max(longest, wn);
  }
  cum_len_ = longest + 1;
  noise_n_window_ = std::max(2, static_cast<int>(std::lround(s_.noise_window_s * rate_hz_)));
  if (!(s_.noise_ratio > 1.0)) throw std::invalid_argument("noise_ratio must be > 1");
  // the budget shared by every channel and window, one test each per epoch, two-sided
  const double tests_per_hour = 3600.0 * rate_hz_ * n_ * static_cast<double>(window_n_.size());
  const double per_test = s_.false_alarms_per_hour / tests_per_hour;
  if (!(per_test > 0 && per_test < 0.5)) throw std::invalid_argument("false_alarms_per_hour out of range");
  z_ = boost::math::quantile(boost::math::complement(boost::math::normal(), per_test / 2.0));
  reset();
}

void UnitArrayMonitor::reset() {
  epochs_ = 0;
  calibrated_ = false;
  in_fault_ = false;
  quiet_ = 0;
  isolated_.assign(static_cast<std::size_t>(n_), 0);
  ring_.assign(static_cast<std::size_t>(n_), std::vector<double>(static_cast<std::size_t>(ring_len_), kNaN));
  head_ = 0;
  hist_.assign(static_cast<std::size_t>(n_), std::vector<double>(static_cast<std::size_t>(retime_n_), kNaN));
  hist_count_ = 0;
  offset_.assign(static_cast<std::size_t>(groups_), 0.0);
  offset_sigma_.assign(static_cast<std::size_t>(groups_), 0.0);
  back_.assign(static_cast<std::size_t>(groups_), 0.0);
  delay_ = 0.0;
  bias_.assign(static_cast<std::size_t>(n_), 0.0);
  bias_var_.assign(static_cast<std::size_t>(n_), 0.0);
  noise_var_.assign(static_cast<std::size_t>(n_), 0.0);
  diff_var_.assign(static_cast<std::size_t>(n_), 0.0);
  noise_n_ = 0;
  window_var_.assign(window_n_.size(), 0.0);
  thresholds_deg_.assign(window_n_.size(), s_.angle_tolerance_deg);
  const std::size_t units = static_cast<std::size_t>(std::count_if(group_unit_.begin(), group_unit_.end(), [](int u) { return u >= 0; }));
  scale_.assign(3 * units, 0.0);
  scale_sigma_.assign(3 * units, 0.0);
  misalign_.assign(units, 0.0);
  misalign_sigma_.assign(units, 0.0);
  last_raw_.assign(static_cast<std::size_t>(n_), kNaN);
  repeats_.assign(static_cast<std::size_t>(n_), 0);
  y_.assign(static_cast<std::size_t>(n_), 0.0);
  r_.assign(static_cast<std::size_t>(n_), 0.0);
  score_.assign(static_cast<std::size_t>(n_), 0.0);
  since_retime_ = 0;
  reset_statistics();
  out_ = ArrayDecision{};
}

void UnitArrayMonitor::reset_statistics() {
  cum_.assign(static_cast<std::size_t>(n_), std::vector<double>(static_cast<std::size_t>(cum_len_), 0.0));
  cum_head_ = 0;
  cum_count_ = 0;
  integral_.assign(static_cast<std::size_t>(n_), 0.0);
  sq_.assign(static_cast<std::size_t>(n_), std::vector<double>(static_cast<std::size_t>(noise_n_window_), 0.0));
  sq_sum_.assign(static_cast<std::size_t>(n_), 0.0);
  last_r_.assign(static_cast<std::size_t>(n_), 0.0);
  sq_head_ = 0;
  sq_count_ = 0;
  accused_ = -1;
  confirm_count_ = 0;
  quiet_ = 0;
}

CalibrationState UnitArrayMonitor::state() const {
  if (!calibrated_) return CalibrationState::calibrating;
  return in_fault_ ? CalibrationState::frozen : CalibrationState::tracking;
}

const UnitArrayMonitor::Estimators& UnitArrayMonitor::estimators(std::uint64_t mask) {
  if (last_est_ && mask == last_mask_) return *last_est_;
  auto it = cache_.find(mask);
  if (it == cache_.end()) {
    if (cache_.size() >= 256) cache_.clear();  // many different gaps: start over rather than grow
    it = cache_.emplace(mask, make_estimators(mask)).first;
  }
  last_mask_ = mask;
  last_est_ = &it->second;
  return it->second;
}

UnitArrayMonitor::Estimators UnitArrayMonitor::make_estimators(std::uint64_t mask) const {
  Estimators e;
  bool ok = false;
  e.all = masked_pinv(h_, mask, ok);
  e.all_ok = ok;
  if (!ok) e.all.setZero();
  for (int g = 0; g < groups_; ++g) {
    std::uint64_t others = mask;
    for (int c : members_[static_cast<std::size_t>(g)]) others &= ~(std::uint64_t{1} << c);
    bool ok_g = false;
    e.others.push_back(masked_pinv(h_, others, ok_g));
    e.can.push_back(ok_g ? 1 : 0);
  }
  return e;
}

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

// The healthy history in time order: the last `count` epochs, per channel.
static std::vector<std::vector<double>> ordered(const std::vector<std::vector<double>>& hist, long hist_count, long count) {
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
static std::vector<std::vector<double>> low_passed(const std::vector<std::vector<double>>& raw, long count, long half) {
  std::vector<std::vector<double>> x(raw.size(), std::vector<double>(static_cast<std::size_t>(count), std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t c = 0; c < raw.size(); ++c)
    for (long t = half; t + half < count; ++t) {
      double s = 0.0;
      for (long i = t - half; i <= t + half; ++i) s += raw[c][static_cast<std::size_t>(i)];
      x[c][static_cast<std::size_t>(t)] = s / static_cast<double>(2 * half + 1);
    }
  return x;
}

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
  // the reference's body rate, at its own (estimated) time
  std::vector<Eigen::Vector3d> w(static_cast<std::size_t>(count), Eigen::Vector3d::Zero());
  std::vector<std::uint8_t> w_ok(static_cast<std::size_t>(count), 1);
  const double ref_off = offset_[static_cast<std::size_t>(ref)];
  for (long t = 0; t < count; ++t) {
    Eigen::VectorXd m = Eigen::VectorXd::Zero(n_);
    for (int c : members_[static_cast<std::size_t>(ref)]) {
      const double v = at_fraction(x[static_cast<std::size_t>(c)], static_cast<double>(t) - ref_off);
      if (!std::isfinite(v)) w_ok[static_cast<std::size_t>(t)] = 0;
      m(c) = std::isfinite(v) ? v : 0.0;
    }
    w[static_cast<std::size_t>(t)] = pinv * m;
  }
  const double lmax = s_.max_time_offset_s * rate_hz_;
  const long margin = static_cast<long>(std::ceil(lmax)) + 2;
  for (int g = 0; g < groups_; ++g) {
    if (g == ref) continue;
    const auto& mem = members_[static_cast<std::size_t>(g)];
    // disagreement with the reference after removing each channel's mean (its bias), per
    // sample and summed over the group's channels, for a trial offset l
    auto cost = [&](double l, long* used) {
      double total = 0.0;
      long n_used = 0;
      for (int c : mem) {
        double s1 = 0.0, s2 = 0.0;
        long n = 0;
        for (long t = margin; t < count - margin; ++t) {
          if (!w_ok[static_cast<std::size_t>(t)]) continue;
          const double v = at_fraction(x[static_cast<std::size_t>(c)], static_cast<double>(t) - l);
          if (!std::isfinite(v)) continue;
          const double d = v - h_.row(c).dot(w[static_cast<std::size_t>(t)]);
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
    };
    // coarse to fine: whole samples over the range (or +-1 around the current offset when
    // re-estimating), then quarter samples around the best, then a parabola
    double best_l = refine_only ? offset_[static_cast<std::size_t>(g)] : 0.0, best_c = std::numeric_limits<double>::infinity();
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
    if (!std::isfinite(best_c)) continue;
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
    if (refine_only) {
      // a re-estimate moves the offset halfway: one noisy window does not jump it
      if (sigma < 0.5) offset_[static_cast<std::size_t>(g)] = 0.5 * (offset_[static_cast<std::size_t>(g)] + l_hat);
    } else {
      offset_[static_cast<std::size_t>(g)] = l_hat;
    }
    offset_sigma_[static_cast<std::size_t>(g)] = sigma;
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
    const auto& mem = members_[static_cast<std::size_t>(g)];
    if (group_unit_[static_cast<std::size_t>(g)] < 0) continue;
    const std::size_t slot = unit_slot++;
    if (mem.size() != 3) continue;
    std::uint64_t all = 0, own = 0;
    for (int c = 0; c < n_; ++c) all |= std::uint64_t{1} << c;
    for (int c : mem) own |= std::uint64_t{1} << c;
    bool ok_o = false, ok_u = false;
    const Eigen::MatrixXd po = masked_pinv(h_, all & ~own, ok_o), pu = masked_pinv(h_, own, ok_u);
    if (!ok_o || !ok_u) continue;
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
    if (rows.size() < 20 || std::abs(xtx.determinant()) < 1e-12) continue;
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
}

void UnitArrayMonitor::finish_calibration(long /*k*/) {
  const long count = std::min(calib_n_, hist_count_);
  const auto x = ordered(hist_, hist_count_, count);
  estimate_offsets(x, count, false);
  // biases: the mean least-squares residual of the aligned samples; noise: the leave-one-unit-out
  // residual per sample, and the integrated residual's spread over each window
  std::vector<double> sum(static_cast<std::size_t>(n_), 0.0);
  std::vector<std::vector<double>> e_hist(static_cast<std::size_t>(n_)), r_hist(static_cast<std::size_t>(n_));
  std::uint64_t all = 0;
  for (int c = 0; c < n_; ++c) all |= std::uint64_t{1} << c;
  const Estimators& est = estimators(all);
  const long margin = max_back_ + 2;
  Eigen::VectorXd m(n_);
  for (long t = margin; t < count; ++t) {
    if (!aligned_at(x, t, false, m)) continue;
    const Eigen::Vector3d w = est.all * m;
    for (int c = 0; c < n_; ++c) e_hist[static_cast<std::size_t>(c)].push_back(m(c) - h_.row(c).dot(w));
  }
  const auto samples = static_cast<long>(e_hist.front().size());
  if (samples < 10) {  // hardly a complete epoch (gaps everywhere): calibrate on the next stretch
    hist_count_ = 0;
    return;
  }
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
  // leave-one-unit-out residuals of the debiased aligned samples
  for (long t = margin, row = 0; t < count; ++t) {
    if (!aligned_at(x, t, true, m)) continue;
    ++row;
    for (int g = 0; g < groups_; ++g) {
      const Eigen::Vector3d wo = est.others[static_cast<std::size_t>(g)] * m;
      for (int c : members_[static_cast<std::size_t>(g)]) r_hist[static_cast<std::size_t>(c)].push_back(m(c) - h_.row(c).dot(wo));
    }
  }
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
    thresholds_deg_[i] = std::max(s_.angle_tolerance_deg, z_ * std::sqrt(window_var_[i]));
  }
  estimate_scale(x, count);
  calibrated_ = true;
  since_retime_ = 0;
  reset_statistics();
}

void UnitArrayMonitor::isolate(std::uint64_t mask, long k, FaultClass kind) {
  int lowest = -1;
  for (int c = 0; c < n_; ++c)
    if ((mask >> c) & 1U) {
      isolated_[static_cast<std::size_t>(c)] = 1;
      if (lowest < 0) lowest = c;
    }
  out_.isolated = lowest;
  out_.isolated_mask = mask;
  out_.fault.channel = lowest;
  out_.fault.kind = kind;
  out_.fault.onset_k = k;
  in_fault_ = false;  // the group goes on without it: a later fault is a new detection
  reset_statistics();
}

const ArrayDecision& UnitArrayMonitor::step(long k, const double* raw, const std::uint8_t* active) {
  out_.isolated = -1;
  out_.isolated_mask = 0;
  out_.accused = -1;
  out_.confirmations = 0;
  out_.confidence = 0.0;
  out_.fault = FaultEstimate{};
  out_.has_estimate = false;
  ++epochs_;
  head_ = (head_ + 1) % ring_len_;
  const std::size_t hslot = static_cast<std::size_t>(hist_count_ % retime_n_);
  for (int c = 0; c < n_; ++c) {
    const auto u = static_cast<std::size_t>(c);
    const bool have = active[c] && !isolated_[u] && std::isfinite(raw[c]);
    const double v = have ? raw[c] : kNaN;
    ring_[u][static_cast<std::size_t>(head_)] = v;
    hist_[u][hslot] = v;
    if (have) {
      repeats_[u] = raw[c] == last_raw_[u] ? repeats_[u] + 1 : 0;
      last_raw_[u] = raw[c];
    }
  }
  if (!in_fault_) ++hist_count_;  // the healthy history: frozen while a fault is detected
  if (!calibrated_) {
    if (hist_count_ >= calib_n_) finish_calibration(k);
    out_.calibrated = calibrated_;
    out_.fault_detected = false;
    return out_;
  }
  // calibrated samples at the aligned epoch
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
  const Estimators& est = estimators(mask);
  const Eigen::Map<const Eigen::VectorXd> y(y_.data(), n_);
  const Eigen::Vector3d w = est.all * y;
  out_.has_estimate = est.all_ok;
  out_.estimate_deg_s = w;
  const double gain = 1.0 / (s_.tracking_s * rate_hz_);
  for (int g = 0; g < groups_; ++g) {
    const bool can = est.can[static_cast<std::size_t>(g)] != 0;
    const Eigen::Vector3d wo = can ? Eigen::Vector3d(est.others[static_cast<std::size_t>(g)] * y) : Eigen::Vector3d::Zero();
    for (int c : members_[static_cast<std::size_t>(g)]) {
      const auto u = static_cast<std::size_t>(c);
      r_[u] = can && ((mask >> c) & 1U) ? y_[u] - h_.row(c).dot(wo) : 0.0;
    }
  }
  if (!in_fault_) {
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
  // integrated residuals (deg) and their windows
  cum_head_ = (cum_head_ + 1) % cum_len_;
  ++cum_count_;
  double pooled[16] = {0};
  const std::size_t nw = std::min<std::size_t>(window_n_.size(), 16);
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
  // residual power against the median channel's (noise added to one channel or unit)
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
  if (!in_fault_) {
    for (std::size_t i = 0; i < nw; ++i) {
      if (cum_count_ < window_n_[i]) continue;
      window_var_[i] += gain * (pooled[i] / static_cast<double>(std::max(1, __builtin_popcountll(mask))) - window_var_[i]);
      thresholds_deg_[i] = std::max(s_.angle_tolerance_deg, z_ * std::sqrt(window_var_[i]));
    }
    if (++since_retime_ >= retime_n_ && hist_count_ >= retime_n_) {
      const auto x = ordered(hist_, hist_count_, retime_n_);
      estimate_offsets(x, retime_n_, true);
      estimate_scale(x, retime_n_);
      since_retime_ = 0;
    }
  }
  // a frozen or dead unit: every axis repeating its last raw value
  for (int g = 0; g < groups_; ++g) {
    const auto& mem = members_[static_cast<std::size_t>(g)];
    bool frozen = true;
    std::uint64_t gm = 0;
    for (int c : mem) {
      const auto u = static_cast<std::size_t>(c);
      frozen = frozen && !isolated_[u] && repeats_[u] + 1 >= s_.stuck_epochs;
      gm |= std::uint64_t{1} << c;
    }
    if (frozen) {
      out_.fault_detected = true;
      out_.statistic = 1.0;
      isolate(gm, k - s_.stuck_epochs + 1, FaultClass::stuck);
      return out_;
    }
  }
  int best_c = -1;
  for (int c = 0; c < n_; ++c)
    if (!isolated_[static_cast<std::size_t>(c)] && (best_c < 0 || score_[static_cast<std::size_t>(c)] > score_[static_cast<std::size_t>(best_c)])) best_c = c;
  const double best = best_c >= 0 ? score_[static_cast<std::size_t>(best_c)] : 0.0;
  double second = 0.0;
  for (int c = 0; c < n_ && best_c >= 0; ++c)
    if (group_[static_cast<std::size_t>(c)] != group_[static_cast<std::size_t>(best_c)])
      second = std::max(second, score_[static_cast<std::size_t>(c)]);
  out_.statistic = best;
  out_.threshold = 1.0;
  const bool fired = best > 1.0;
  if (fired) {
    in_fault_ = true;
    quiet_ = 0;
  } else if (in_fault_ && best < 0.5 && ++quiet_ >= release_n_) {
    in_fault_ = false;  // a transient: the alarm is over, nothing isolated
    accused_ = -1;
    confirm_count_ = 0;
  }
  out_.fault_detected = in_fault_;
  if (!in_fault_) return out_;
  const bool clear = fired && best >= s_.margin * second;
  const int acc = clear ? best_c : -1;
  confirm_count_ = acc >= 0 && acc == accused_ ? confirm_count_ + 1 : (acc >= 0 ? 1 : 0);
  accused_ = acc;
  out_.accused = acc;
  out_.confirmations = static_cast<unsigned>(confirm_count_);
  out_.confidence = std::min(1.0, static_cast<double>(confirm_count_) / static_cast<double>(confirm_n_));
  if (acc >= 0) {
    out_.fault.channel = acc;
    out_.fault.kind = FaultClass::step;
    // the shortest window that fired: its mean is the fault's size, its start the onset
    for (std::size_t i = 0; i < nw; ++i) {
      const auto u = static_cast<std::size_t>(acc);
      const double past = cum_count_ > window_n_[i] ? cum_[u][static_cast<std::size_t>((cum_head_ - window_n_[i] + cum_len_) % cum_len_)] : 0.0;
      const double d = integral_[u] - past;
      if (std::abs(d) > thresholds_deg_[i]) {
        out_.fault.magnitude = d / (static_cast<double>(window_n_[i]) * dt_s_);
        out_.fault.onset_k = k - static_cast<long>(std::lround(delay_)) - window_n_[i] + 1;
        break;
      }
    }
  }
  if (acc >= 0 && confirm_count_ >= confirm_n_) {
    // the whole unit when another of its axes fires too
    const int g = group_[static_cast<std::size_t>(acc)];
    std::uint64_t m = std::uint64_t{1} << acc;
    int firing = 0;
    for (int c : members_[static_cast<std::size_t>(g)])
      if (!isolated_[static_cast<std::size_t>(c)] && score_[static_cast<std::size_t>(c)] > 1.0) ++firing;
    if (firing >= 2)
      for (int c : members_[static_cast<std::size_t>(g)])
        if (!isolated_[static_cast<std::size_t>(c)]) m |= std::uint64_t{1} << c;
    const FaultEstimate keep = out_.fault;
    isolate(m, k, FaultClass::step);
    out_.fault = keep;
    out_.fault_detected = true;
  }
  return out_;
}

void UnitArrayMonitor::report(std::vector<CalibrationEntry>& out) const {
  for (int g = 0; g < groups_; ++g) {
    const int unit = group_unit_[static_cast<std::size_t>(g)];
    const int ch = members_[static_cast<std::size_t>(g)].front();
    // reported as how late the unit's samples are against the reference unit's (s)
    out.push_back({"time_offset_s", unit, unit >= 0 ? -1 : ch, -offset_[static_cast<std::size_t>(g)] * dt_s_,
                   offset_sigma_[static_cast<std::size_t>(g)] * dt_s_});
  }
  for (int c = 0; c < n_; ++c) {
    const auto u = static_cast<std::size_t>(c);
    const int unit = group_unit_[static_cast<std::size_t>(group_[u])];
    out.push_back({"bias_deg_s", unit, c, bias_[u], std::sqrt(bias_var_[u])});
    const double sig = std::sqrt(noise_var_[u]);
    out.push_back({"noise_sigma_deg_s", unit, c, sig, noise_n_ > 1 ? sig / std::sqrt(2.0 * static_cast<double>(noise_n_)) : 0.0});
  }
  std::size_t slot = 0;
  for (int g = 0; g < groups_; ++g) {
    const int unit = group_unit_[static_cast<std::size_t>(g)];
    if (unit < 0) continue;
    for (int a = 0; a < 3 && a < static_cast<int>(members_[static_cast<std::size_t>(g)].size()); ++a)
      out.push_back({"scale_error", unit, members_[static_cast<std::size_t>(g)][static_cast<std::size_t>(a)],
                     scale_[3 * slot + static_cast<std::size_t>(a)], scale_sigma_[3 * slot + static_cast<std::size_t>(a)]});
    out.push_back({"misalignment_rad", unit, -1, misalign_[slot], misalign_sigma_[slot]});
    ++slot;
  }
  for (std::size_t i = 0; i < window_n_.size(); ++i) {
    const std::string w = std::to_string(static_cast<int>(std::lround(1000.0 * window_n_[i] * dt_s_)));
    out.push_back({"window_sigma_deg_" + w + "ms", -1, -1, std::sqrt(window_var_[i]), 0.0});
    out.push_back({"threshold_deg_" + w + "ms", -1, -1, thresholds_deg_[i], 0.0});
  }
}

}  // namespace fdi
