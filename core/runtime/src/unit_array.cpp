// UnitArrayMonitor: construction, reset, the order of work in an epoch, the report. The
// concerns live beside it: unit_array_alignment.cpp (time offsets), unit_array_calibration.cpp
// (biases, noise, thresholds, scale and their tracking), unit_array_residuals.cpp (residuals and
// detection statistics), unit_array_isolation.cpp (culprit, confirmation, frozen units).
#include "fdi/runtime/unit_array.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <stdexcept>

#include "unit_array_detail.hpp"

namespace fdi {

namespace unit_array_detail {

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

}  // namespace unit_array_detail

using unit_array_detail::kNaN;
using unit_array_detail::masked_pinv;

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
  if (s_.unit != "deg_s" && s_.unit != "m_s2") throw std::invalid_argument("unit '" + s_.unit + "' is not deg_s or m_s2");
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
  thresholds_deg_.assign(window_n_.size(), s_.integral_tolerance);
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

const ArrayDecision& UnitArrayMonitor::step(long k, const double* raw, const std::uint8_t* active) {
  begin_epoch();
  store_samples(raw, active);
  if (!in_fault_) ++hist_count_;  // the healthy history: frozen while a fault is detected
  if (!calibrated_) {
    if (hist_count_ >= calib_n_) finish_calibration(k);
    out_.calibrated = calibrated_;
    out_.fault_detected = false;
    return out_;
  }
  // calibrated samples at the aligned epoch, the recovered rate, the residuals
  const std::uint64_t mask = aligned_samples();
  const Estimators& est = estimators(mask);
  const Eigen::Vector3d w = recover(est);
  residuals(est, mask);
  const double gain = 1.0 / (s_.tracking_s * rate_hz_);
  if (!in_fault_) track_noise(mask, w, gain);
  // the detection statistics: integrated residuals over the windows, residual power
  double pooled[kMaxWindows] = {0};
  const std::size_t nw = std::min<std::size_t>(window_n_.size(), kMaxWindows);
  integrate_residuals(pooled, nw);
  score_noise();
  if (!in_fault_) {
    track_windows(pooled, nw, mask, gain);
    retime_if_due();
  }
  // isolation: a frozen unit at once, else the clear culprit once confirmed
  if (isolate_frozen_unit(k)) return out_;
  double best = 0.0, second = 0.0;
  const int best_c = best_channel(best, second);
  out_.statistic = best;
  out_.threshold = 1.0;
  const bool fired = best > 1.0;
  update_alarm(fired, best);
  out_.fault_detected = in_fault_;
  if (!in_fault_) return out_;
  const bool clear = fired && best >= s_.margin * second;
  const int acc = accuse(k, clear ? best_c : -1, nw);
  if (acc >= 0 && confirm_count_ >= confirm_n_) commit(k, acc);
  return out_;
}

void UnitArrayMonitor::begin_epoch() {
  out_.isolated = -1;
  out_.isolated_mask = 0;
  out_.accused = -1;
  out_.confirmations = 0;
  out_.confidence = 0.0;
  out_.fault = FaultEstimate{};
  out_.has_estimate = false;
  ++epochs_;
}

void UnitArrayMonitor::store_samples(const double* raw, const std::uint8_t* active) {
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
}

void UnitArrayMonitor::report(std::vector<CalibrationEntry>& out) const {
  // names carry the unit: bias_deg_s / window_sigma_deg_500ms for gyros, bias_m_s2 /
  // window_sigma_m_s_500ms for accelerometers (the windows hold integrals: deg, m/s)
  const bool accel = s_.unit == "m_s2";
  const std::string value_unit = accel ? "m_s2" : "deg_s";
  const std::string integral_unit = accel ? "m_s" : "deg";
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
    out.push_back({"bias_" + value_unit, unit, c, bias_[u], std::sqrt(bias_var_[u])});
    const double sig = std::sqrt(noise_var_[u]);
    out.push_back({"noise_sigma_" + value_unit, unit, c, sig, noise_n_ > 1 ? sig / std::sqrt(2.0 * static_cast<double>(noise_n_)) : 0.0});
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
    out.push_back({"window_sigma_" + integral_unit + "_" + w + "ms", -1, -1, std::sqrt(window_var_[i]), 0.0});
    out.push_back({"threshold_" + integral_unit + "_" + w + "ms", -1, -1, thresholds_deg_[i], 0.0});
  }
}

}  // namespace fdi
