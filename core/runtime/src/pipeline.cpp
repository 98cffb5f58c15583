#include "fdi/runtime/pipeline.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "fdi/model/error.hpp"

namespace fdi {

FdiPipeline::FdiPipeline(const GroupModel& group, std::unique_ptr<IsolationStrategy> strategy)
    : group_(group), strategy_(std::move(strategy)), n_(static_cast<int>(group.h.rows())) {
  validate_group(group_);
  main_filters_.assign(static_cast<std::size_t>(n_), ChannelFilter(group_.filters));
  helper_filters_.assign(static_cast<std::size_t>(group_.helper_count), ChannelFilter(group_.filters));
  delay_ = main_filters_.front().delay_samples();
  main_f_.assign(static_cast<std::size_t>(n_), 0.0);
  helper_f_.assign(static_cast<std::size_t>(group_.helper_count), 0.0);
  active_.assign(static_cast<std::size_t>(n_), 1);
  usable_ = active_;
  built_ = active_;
  warm_.assign(static_cast<std::size_t>(n_ + group_.helper_count), 0);
  restart_.assign(warm_.size(), 0);
  rebuild();
}

void FdiPipeline::reset() {
  for (auto& f : main_filters_) f.reset();
  for (auto& f : helper_filters_) f.reset();
  active_.assign(static_cast<std::size_t>(n_), 1);
  usable_ = active_;
  built_ = active_;
  std::fill(warm_.begin(), warm_.end(), 0);
  std::fill(restart_.begin(), restart_.end(), 0);
  helper_isolated_ = false;
  disabled_by_helper_ = false;
  out_ = PipelineOutput{};
  if (strategy_) strategy_->reset();
  rebuild();
}

void FdiPipeline::restart_filters() {
  std::fill(restart_.begin(), restart_.end(), 1);
  std::fill(warm_.begin(), warm_.end(), 0);
  out_.ready = false;
  // A restarted source may be a power-cycled assembly with new turn-on biases: the strategy
  // starts over (parity_glr calibrates its offset again). Isolations stay latched.
  if (strategy_) strategy_->reset();
}

bool FdiPipeline::restore_isolation(int c) {
  if (c < 0 || c >= n_ || !active_[static_cast<std::size_t>(c)]) return false;
  active_[static_cast<std::size_t>(c)] = 0;
  usable_[static_cast<std::size_t>(c)] = 0;
  out_.isolated.push_back(c);
  rebuild();
  return true;
}

int FdiPipeline::clear_isolation(int c) {
  int released = 0;
  std::vector<int> kept;
  for (int i : out_.isolated) {
    if (c >= 0 && i != c) {
      kept.push_back(i);
      continue;
    }
    ++released;
    if (i < n_) {
      const auto u = static_cast<std::size_t>(i);
      active_[u] = 1;
      restart_[u] = 1;  // a replaced sensor: its filter starts over
      warm_[u] = 0;
    } else {  // the helper (channel n_): in use again, its filters restart
      helper_isolated_ = false;
      for (std::size_t h = static_cast<std::size_t>(n_); h < warm_.size(); ++h) {
        restart_[h] = 1;
        warm_[h] = 0;
      }
      if (disabled_by_helper_) {  // disabled only because the helper was gone
        disabled_by_helper_ = false;
        out_.strategy_disabled = false;
        out_.strategy_error.clear();
      }
    }
  }
  out_.isolated = std::move(kept);
  if (released == 0) return 0;
  out_.detected = false;
  out_.isolation = IsolationOutput{};
  if (strategy_) strategy_->reset();
  return released;
}

void FdiPipeline::replace_strategy(std::unique_ptr<IsolationStrategy> strategy) {
  strategy_ = std::move(strategy);
  out_.strategy_disabled = false;
  disabled_by_helper_ = false;
  out_.strategy_error.clear();
  out_.detected = false;
  out_.isolation = IsolationOutput{};
}

void FdiPipeline::rebuild() {
  built_ = usable_;
  std::vector<bool> mask(built_.begin(), built_.end());
  int on = 0;
  for (auto a : built_) on += a;
  out_.usable_mains = on;
  out_.used_mask = 0;
  MatrixX3 sub(std::max(on, 0), 3);
  std::vector<int> cols;
  for (int i = 0, r = 0; i < n_; ++i)
    if (built_[static_cast<std::size_t>(i)]) {
      sub.row(r++) = group_.h.row(i);
      cols.push_back(i);
    }
  // the channels left must span 3 dimensions (with 3-axis units, 4 channels may not: one unit
  // and a second unit's x, minus any of the first's, leave two axes)
  estimable_ = false;
  if (on >= 3) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(sub);
    estimable_ = svd.singularValues()(2) > 1e-6 * svd.singularValues()(0);
  }
  if (!estimable_) {  // nothing to estimate with (reported as not ready)
    estimator_ = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n_);
    out_.gdop = 0.0;
    out_.can_detect = false;
    detector_ = nullptr;
    return;
  }
  for (int i : cols) out_.used_mask |= std::uint64_t{1} << i;
  // eq. 2.36 on what is left: w = H_used^+ m_used
  const auto pinv = pseudo_inverse(sub);
  estimator_ = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n_);
  for (int c = 0; c < on; ++c) estimator_.col(cols[static_cast<std::size_t>(c)]) = pinv.col(c);
  out_.gdop = gdop(sub);
  normal_inv_ = (sub.transpose() * sub).inverse();
  out_.can_detect = on >= 4;
  detector_ = nullptr;
  if (out_.can_detect) {
    try {  // every left-out group must span 3 dimensions too (not so for some sets of units)
      detector_ = std::make_unique<GroupDetector>(group_.h, group_.tau_deg_s, mask);
    } catch (const ModelError&) {
      out_.can_detect = false;
    }
  }
}

const PipelineOutput& FdiPipeline::step(long k, const double* main_raw, const double* helper_raw,
                                        const std::uint8_t* present) {
  out_.isolated_now = -1;
  last_k_ = k;
  const int total = n_ + group_.helper_count;
  for (int i = 0; i < total; ++i) {
    const auto u = static_cast<std::size_t>(i);
    ChannelFilter& f = i < n_ ? main_filters_[u] : helper_filters_[u - static_cast<std::size_t>(n_)];
    double& y = i < n_ ? main_f_[u] : helper_f_[u - static_cast<std::size_t>(n_)];
    if (present && !present[i]) {  // a gap: this channel's filter restarts at its next sample
      restart_[u] = 1;
      warm_[u] = 0;
      continue;
    }
    if (restart_[u]) {
      f.reset();
      restart_[u] = 0;
    }
    warm_[u] = f.push(i < n_ ? main_raw[i] : helper_raw[i - n_], y) ? 1 : 0;
  }
  int usable = 0;
  int active = 0;
  for (int i = 0; i < n_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    usable_[u] = static_cast<std::uint8_t>(active_[u] && warm_[u]);
    usable += usable_[u];
    active += active_[u];
  }
  if (usable_ != built_) rebuild();
  bool helpers_warm = true;
  for (int i = n_; i < total; ++i) helpers_warm = helpers_warm && warm_[static_cast<std::size_t>(i)];
  // The estimate needs 3 usable mains; at start-up (and after a restart) every filter of the
  // channels still in use must be warm first, as in the thesis.
  const bool ready = usable >= 3 && estimable_ && (out_.ready || (usable == active && helpers_warm));
  out_.ready = ready;
  if (!ready) return out_;
  out_.filtered_k = k - delay_;
  Eigen::Vector3d least_squares = estimator_ * Eigen::Map<const Eigen::VectorXd>(main_f_.data(), n_);
  out_.estimate_deg_s = least_squares;
  const bool owned = strategy_ && !out_.strategy_disabled && strategy_->owns_detection();
  if (!owned) {  // the thesis's test (an owning strategy reports its own below)
    out_.threshold = group_.tau_deg_s;
    out_.alarm = detector_ && detector_->update(main_f_.data());
    out_.statistic_deg_s = detector_ ? detector_->last_statistic() : 0.0;
    if (out_.alarm) out_.detected = true;  // latched until an isolation
  }
  out_.isolation_paused = group_.helper_count > 0 && !helpers_warm;
  // Isolation runs only after detection (sec. 3.3), and only with every helper channel present;
  // a strategy that owns detection runs on every epoch and decides detection itself.
  if (strategy_ && !out_.strategy_disabled && (out_.detected || owned) && !out_.isolation_paused) {
    IsolationEpoch e;
    e.k = k;
    e.main = main_f_.data();
    e.active = usable_.data();
    e.helper = group_.helper_count && !helper_isolated_ ? helper_f_.data() : nullptr;
    e.detected = out_.detected;
    e.statistic_deg_s = out_.statistic_deg_s;
    e.main_raw = main_raw;
    e.helper_raw = e.helper ? helper_raw : nullptr;
    std::string err;
    IsolationOutput iso;
    if (!strategy_->evaluate(e, iso, err)) {
      out_.strategy_disabled = true;  // reported; detection and estimation go on
      out_.strategy_error = strategy_->name() + ": " + err;
    } else {
      out_.isolation = iso;
      if (owned) {
        out_.alarm = iso.fault_detected;
        out_.statistic_deg_s = iso.statistic;
        out_.threshold = iso.threshold;
        out_.detected = iso.fault_detected;  // the strategy owns the fault state too
      }
      const int c = iso.isolated;
      if (c == n_ && owned) {
        // a strategy that owns detection goes on without the helper (detection on the mains)
        if (!helper_isolated_) {
          helper_isolated_ = true;
          out_.isolated_now = c;
          out_.isolated.push_back(c);
          out_.detected = false;
          // not reset: a strategy that owns detection sees the new channel set in the epoch
          // (no helper from now on) and keeps what it learnt (biases, cluster members)
        }
      } else if (c == n_) {
        // the helper itself was isolated: no main is dropped, isolation is over
        out_.isolated_now = c;
        out_.isolated.push_back(c);
        out_.strategy_disabled = true;
        disabled_by_helper_ = true;
        out_.strategy_error = strategy_->name() + ": helper isolated as faulty; no isolation possible";
      } else if (c >= 0 && c < n_ && usable_[static_cast<std::size_t>(c)]) {
        // recovery: drop the channel (sec. 3.5), or every channel of a unit committed at once
        const std::uint64_t mask = iso.isolated_mask ? iso.isolated_mask : std::uint64_t{1} << c;
        for (int i = 0; i < n_; ++i) {
          const auto u = static_cast<std::size_t>(i);
          if (!((mask >> i) & 1U) || !active_[u]) continue;
          active_[u] = 0;
          usable_[u] = 0;
          out_.isolated.push_back(i);
        }
        out_.isolated_now = c;
        out_.detected = false;
        if (!owned) strategy_->reset();  // an owning strategy sees the channel set in main_active
        rebuild();
        least_squares = estimator_ * Eigen::Map<const Eigen::VectorXd>(main_f_.data(), n_);
        out_.estimate_deg_s = least_squares;
      }
      // a strategy that calibrates its channels (imu_array: time offsets, biases) fuses them
      // better than least squares on the raw values
      if (iso.has_estimate) out_.estimate_deg_s = iso.estimate;
    }
  }
  update_covariance(least_squares);
  return out_;
}

void FdiPipeline::update_covariance(const Eigen::Vector3d& w) {
  // the least-squares residual of the mains in use (w: their least-squares estimate): n_used - 3
  // degrees of freedom
  double sum = 0.0;
  int used = 0;
  for (int i = 0; i < n_; ++i) {
    if (!((out_.used_mask >> i) & 1U)) continue;
    const double r = main_f_[static_cast<std::size_t>(i)] - group_.h.row(i).dot(w);
    sum += r * r;
    ++used;
  }
  if (used > 3 && std::isfinite(sum)) {
    const double s2 = sum / static_cast<double>(used - 3);
    const double alpha = std::min(1.0, group_.dt_s() / 1.0);  // an average over about 1 s
    noise_var_deg2_s2_ = noise_var_deg2_s2_ < 0.0 ? s2 : noise_var_deg2_s2_ + alpha * (s2 - noise_var_deg2_s2_);
  }
  out_.estimate_cov_deg2_s2 = noise_var_deg2_s2_ > 0.0 ? Eigen::Matrix3d(noise_var_deg2_s2_ * normal_inv_) : Eigen::Matrix3d::Zero();
}

}  // namespace fdi
