#include "fdi/parity.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

#include "fdi/error.hpp"

namespace fdi {

ParitySpace::ParitySpace(const MatrixX3& h, std::vector<double> sigma) : sigma_(std::move(sigma)) {
  const auto n = static_cast<Eigen::Index>(sigma_.size());
  if (h.rows() != n) throw ModelError("parity space: H has " + std::to_string(h.rows()) + " rows for " + std::to_string(n) + " sigmas");
  if (n < 4) throw ModelError("parity space: needs at least 4 channels");
  for (double s : sigma_)
    if (!(s > 0.0) || !std::isfinite(s)) throw ModelError("parity space: every sigma must be > 0");
  Eigen::MatrixXd hw(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) hw.row(i) = h.row(i) / sigma_[static_cast<std::size_t>(i)];
  // Left null space of H~ from the full SVD: the last n-3 left singular vectors.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(hw, Eigen::ComputeFullU);
  if (svd.singularValues()(2) < 1e-12 * svd.singularValues()(0))
    throw ModelError("parity space: the axes do not span 3-D (rank < 3)");
  v_ = svd.matrixU().rightCols(n - 3).transpose();
  s_.resize(n - 3, n);
  s_norm2_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    s_.col(j) = v_.col(j) / sigma_[static_cast<std::size_t>(j)];
    s_norm2_(j) = s_.col(j).squaredNorm();
  }
}

Eigen::VectorXd ParitySpace::parity(const double* m) const {
  const auto n = static_cast<Eigen::Index>(sigma_.size());
  Eigen::VectorXd mw(n);
  for (Eigen::Index i = 0; i < n; ++i) mw(i) = m[i] / sigma_[static_cast<std::size_t>(i)];
  return v_ * mw;
}

void ParitySpace::glr(const Eigen::VectorXd& p, Eigen::VectorXd& statistic, Eigen::VectorXd& magnitude) const {
  const Eigen::VectorXd dots = s_.transpose() * p;
  statistic.resize(dots.size());
  magnitude.resize(dots.size());
  for (Eigen::Index j = 0; j < dots.size(); ++j) {
    if (s_norm2_(j) < 1e-300) {  // a channel the others cannot check: no evidence either way
      statistic(j) = 0.0;
      magnitude(j) = 0.0;
      continue;
    }
    statistic(j) = dots(j) * dots(j) / s_norm2_(j);
    magnitude(j) = dots(j) / s_norm2_(j);
  }
}

std::vector<std::pair<int, int>> ParitySpace::ambiguous_pairs(double tolerance) const {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < channels(); ++i)
    for (int j = i + 1; j < channels(); ++j) {
      const double c = std::abs(s_.col(i).dot(s_.col(j))) / std::sqrt(s_norm2_(i) * s_norm2_(j));
      if (c > 1.0 - tolerance) out.emplace_back(i, j);
    }
  return out;
}

double chi_square_threshold(int dof, double false_alarm_probability) {
  if (dof < 1) throw ModelError("chi-square threshold: dof must be >= 1");
  if (!(false_alarm_probability > 0.0 && false_alarm_probability < 1.0))
    throw ModelError("chi-square threshold: the false-alarm probability must be in (0, 1)");
  const boost::math::chi_squared dist(static_cast<double>(dof));
  return boost::math::quantile(boost::math::complement(dist, false_alarm_probability));
}

double per_test_probability(double false_alarms_per_hour, double tests_per_second) {
  if (!(false_alarms_per_hour > 0.0) || !(tests_per_second > 0.0))
    throw ModelError("false-alarm budget and test rate must be > 0");
  // P(at least one alarm in an hour) ~ budget for small budgets: per test, budget / tests per hour
  return false_alarms_per_hour / (3600.0 * tests_per_second);
}

ParityDetector::ParityDetector(int dof, int window, double threshold)
    : dof_(dof), window_(window), threshold_(threshold) {
  if (dof < 1 || window < 1) throw ModelError("parity detector: dof and window must be >= 1");
  reset();
}

void ParityDetector::reset() {
  ring_.assign(static_cast<std::size_t>(window_), Eigen::VectorXd::Zero(dof_));
  sum_ = Eigen::VectorXd::Zero(dof_);
  mean_ = Eigen::VectorXd::Zero(dof_);
  next_ = 0;
  count_ = 0;
  statistic_ = 0.0;
}

bool ParityDetector::update(const Eigen::VectorXd& p) {
  auto& slot = ring_[static_cast<std::size_t>(next_)];
  sum_ += p - slot;
  slot = p;
  next_ = (next_ + 1) % window_;
  if (count_ < window_) ++count_;
  if (next_ == 0) {  // once per window: a fresh sum, so that rounding cannot drift
    sum_.setZero();
    for (const auto& q : ring_) sum_ += q;
  }
  mean_ = sum_ / static_cast<double>(count_);
  statistic_ = static_cast<double>(count_) * mean_.squaredNorm();  // ~ chi2(dof) when healthy
  return full() && statistic_ > threshold_;
}

}  // namespace fdi
