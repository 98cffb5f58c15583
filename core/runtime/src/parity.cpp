#include "fdi/runtime/parity.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

#include "fdi/model/error.hpp"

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
  // count * |mean|^2 is chi2(dof) for any count, so the test holds before the window is full
  // too (a fault right after the calibration is not left waiting for a window)
  return statistic_ > threshold_;
}

void ParityOffset::reset(int dof, double memory_epochs) {
  if (!(memory_epochs >= 1.0)) throw ModelError("parity offset: the memory must be >= 1 epoch");
  offset_ = Eigen::VectorXd::Zero(dof);
  gain_min_ = 1.0 / memory_epochs;
  var_ = 0.0;
  n_ = 0;
}

void ParityOffset::update(const Eigen::VectorXd& p) {
  const double g = std::max(gain_min_, 1.0 / static_cast<double>(++n_));
  offset_ += (p - offset_) * g;
  var_ = (1.0 - g) * (1.0 - g) * var_ + g * g;  // 1/n while growing, g/(2-g) in the end
}

void FaultEvidence::reset(int dof, long onset_k, double dt_s) {
  n_ = 0;
  onset_k_ = onset_k;
  dt_s_ = dt_s;
  t1_ = t2_ = 0.0;
  sq_ = Eigen::VectorXd::Zero(dof);
  stq_ = Eigen::VectorXd::Zero(dof);
  sqq_ = Eigen::MatrixXd::Zero(dof, dof);
  qmax_ = Eigen::VectorXd::Zero(dof);
  qmax2_ = -1.0;
}

void FaultEvidence::add(const Eigen::VectorXd& q) {
  const double t = static_cast<double>(n_) * dt_s_;
  ++n_;
  t1_ += t;
  t2_ += t * t;
  sq_ += q;
  stq_ += t * q;
  sqq_.noalias() += q * q.transpose();
  if (const double q2 = q.squaredNorm(); q2 > qmax2_) {
    qmax2_ = q2;
    qmax_ = q;
  }
}

FaultEstimate FaultEvidence::classify(const Eigen::VectorXd& s, bool transient, bool stuck) const {
  FaultEstimate e;
  e.onset_k = onset_k_;
  const double s2 = s.squaredNorm();
  if (n_ < 3 || !(s2 > 0.0)) {
    e.kind = n_ > 0 ? FaultClass::step : FaultClass::none;
    if (n_ > 0) e.magnitude = s.dot(sq_) / s2 / static_cast<double>(n_);
    return e;
  }
  const Eigen::VectorXd u = s / s2;  // b_k = u . q_k
  const double var0 = 1.0 / s2;      // var(b_k) when healthy
  const double n = static_cast<double>(n_);
  const double b1 = u.dot(sq_), tb = u.dot(stq_), b2 = u.dot(sqq_ * u);
  const double stt = t2_ - t1_ * t1_ / n;        // sum (t - tbar)^2
  const double sty = tb - t1_ * b1 / n;          // sum (t - tbar)(b - bbar)
  const double syy = std::max(0.0, b2 - b1 * b1 / n);
  const double c1 = stt > 0.0 ? sty / stt : 0.0;
  const double mean = b1 / n;
  const double rss = std::max(0.0, syy - c1 * sty);
  const double ratio = rss / (n - 2.0) / var0;   // ~1 for white noise of the specs
  const double var = var0 * std::max(1.0, ratio);
  const double z_slope = stt > 0.0 ? std::abs(c1) / std::sqrt(var / stt) : 0.0;
  const double t_now = static_cast<double>(n_ - 1) * dt_s_;
  // spike: one sample holds most of the fault energy beyond the noise (sum b^2 - n var0), and
  // that excess is significant
  const double bmax = u.dot(qmax_);
  const double excess = b2 - n * var0;
  const bool spiky = excess > 25.0 * var0 && bmax * bmax > 0.5 * excess;
  // noise increase: residual variance well beyond chi-square's spread (5 sigma of
  // chi2(n-2)/(n-2), i.e. 5 sqrt(2/(n-2))) and at least 4x the spec's, with a mean and trend
  // not large against the spread (not against the mean's standard error: a noise fault is
  // rarely white, and the isolation itself selects a moment when its mean is far from 0)
  const double spread = std::sqrt(rss / (n - 2.0));
  const bool noisy = ratio > 4.0 && ratio > 1.0 + 5.0 * std::sqrt(2.0 / (n - 2.0));
  if (stuck) {
    e.kind = FaultClass::stuck;
    e.magnitude = mean;
  } else if (spiky || (transient && !noisy)) {
    e.kind = FaultClass::spike;
    e.magnitude = spiky ? bmax : mean;
  } else if (noisy && std::abs(mean) < 3.0 * spread && std::abs(c1) * t_now < 3.0 * spread) {
    e.kind = FaultClass::noise_increase;
    e.magnitude = std::sqrt((ratio - 1.0) * var0);
  } else if (z_slope > 5.0 && std::abs(c1) * t_now > 0.5 * std::abs(mean)) {
    e.kind = FaultClass::ramp;
    e.slope_per_s = c1;
    e.magnitude = mean + c1 * (t_now - t1_ / n);  // the fitted size now
  } else {
    e.kind = FaultClass::step;
    e.magnitude = mean;
  }
  return e;
}

}  // namespace fdi
