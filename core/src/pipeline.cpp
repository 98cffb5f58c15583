#include "fdi/pipeline.hpp"

#include "fdi/error.hpp"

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
  rebuild();
}

void FdiPipeline::reset() {
  for (auto& f : main_filters_) f.reset();
  for (auto& f : helper_filters_) f.reset();
  active_.assign(static_cast<std::size_t>(n_), 1);
  out_ = PipelineOutput{};
  if (strategy_) strategy_->reset();
  rebuild();
}

void FdiPipeline::rebuild() {
  std::vector<bool> mask(active_.begin(), active_.end());
  int on = 0;
  for (auto a : active_) on += a;
  MatrixX3 sub(on, 3);
  std::vector<int> cols;
  for (int i = 0, r = 0; i < n_; ++i)
    if (active_[static_cast<std::size_t>(i)]) {
      sub.row(r++) = group_.h.row(i);
      cols.push_back(i);
    }
  // eq. 2.36 on what is left: w = H_active^+ m_active
  const auto pinv = pseudo_inverse(sub);
  estimator_ = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n_);
  for (int c = 0; c < on; ++c) estimator_.col(cols[static_cast<std::size_t>(c)]) = pinv.col(c);
  out_.gdop = gdop(sub);
  out_.can_detect = on >= 4;
  detector_ = out_.can_detect ? std::make_unique<GroupDetector>(group_.h, group_.tau_deg_s, mask) : nullptr;
}

const PipelineOutput& FdiPipeline::step(long k, const double* main_raw, const double* helper_raw) {
  out_.isolated_now = -1;
  bool ready = true;
  for (int i = 0; i < n_; ++i) ready = main_filters_[static_cast<std::size_t>(i)].push(main_raw[i], main_f_[static_cast<std::size_t>(i)]) && ready;
  for (int i = 0; i < group_.helper_count; ++i)
    ready = helper_filters_[static_cast<std::size_t>(i)].push(helper_raw[i], helper_f_[static_cast<std::size_t>(i)]) && ready;
  out_.ready = ready;
  if (!ready) return out_;
  out_.filtered_k = k - delay_;
  out_.estimate_deg_s = estimator_ * Eigen::Map<const Eigen::VectorXd>(main_f_.data(), n_);
  if (detector_) {
    out_.alarm = detector_->update(main_f_.data());
    out_.statistic_deg_s = detector_->last_statistic();
    if (out_.alarm) out_.detected = true;  // latched until an isolation
  } else {
    out_.alarm = false;
    out_.statistic_deg_s = 0.0;
  }
  // Isolation runs only after detection (sec. 3.3).
  if (strategy_ && !out_.strategy_disabled && out_.detected) {
    IsolationEpoch e;
    e.k = k;
    e.main = main_f_.data();
    e.active = active_.data();
    e.helper = group_.helper_count ? helper_f_.data() : nullptr;
    e.detected = true;
    e.statistic_deg_s = out_.statistic_deg_s;
    std::string err;
    IsolationOutput iso;
    if (!strategy_->evaluate(e, iso, err)) {
      out_.strategy_disabled = true;  // reported; detection and estimation go on
      out_.strategy_error = strategy_->name() + ": " + err;
    } else {
      out_.isolation = iso;
      const int c = iso.isolated;
      if (c == n_) {
        // the helper itself was isolated: no main is dropped, isolation is over
        out_.isolated_now = c;
        out_.isolated.push_back(c);
        out_.strategy_disabled = true;
        out_.strategy_error = strategy_->name() + ": helper isolated as faulty; no isolation possible";
      } else if (c >= 0 && c < n_ && active_[static_cast<std::size_t>(c)]) {
        active_[static_cast<std::size_t>(c)] = 0;  // recovery: drop the channel (sec. 3.5)
        out_.isolated_now = c;
        out_.isolated.push_back(c);
        out_.detected = false;
        strategy_->reset();
        rebuild();
        out_.estimate_deg_s = estimator_ * Eigen::Map<const Eigen::VectorXd>(main_f_.data(), n_);
      }
    }
  }
  return out_;
}

}  // namespace fdi
