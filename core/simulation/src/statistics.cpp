#include "fdi/simulation/statistics.hpp"

#include <boost/math/distributions/beta.hpp>
#include <cmath>
#include <stdexcept>

namespace fdi {

Interval clopper_pearson(long x, long n, double alpha) {
  if (n <= 0 || x < 0 || x > n) throw std::invalid_argument("clopper_pearson: need 0 <= x <= n, n > 0");
  const double nd = static_cast<double>(n);
  const double xd = static_cast<double>(x);
  if (x == 0) return {0.0, 1.0 - std::pow(alpha / 2.0, 1.0 / nd)};  // eq. 3.10
  if (x == n) return {std::pow(alpha / 2.0, 1.0 / nd), 1.0};        // eq. 3.11
  // eq. 3.9: Beta quantiles
  const boost::math::beta_distribution<double> lo(xd, nd - xd + 1.0);
  const boost::math::beta_distribution<double> hi(xd + 1.0, nd - xd);
  return {boost::math::quantile(lo, alpha / 2.0), boost::math::quantile(hi, 1.0 - alpha / 2.0)};
}

double reliability_r4(double r) { return std::pow(r, 4); }
double reliability_r5(double r) { return std::pow(r, 5) + 5.0 * std::pow(r, 4) * (1.0 - r); }
double reliability_r5aux(double r) { return std::pow(r, 4) + 4.0 * std::pow(r, 4) * (1.0 - r); }

double reliability_cluster(double r, int n, int max_failed) {
  double acc = 0.0;
  double binom = 1.0;  // C(n, k)
  for (int k = 0; k <= max_failed && k <= n; ++k) {
    if (k > 0) binom = binom * (n - k + 1) / k;
    acc += binom * std::pow(r, n - k) * std::pow(1.0 - r, k);
  }
  return acc;
}

double reliability_r5cl(double r, int n, int max_failed) {
  return std::pow(r, 4) + 4.0 * std::pow(r, 3) * reliability_cluster(r, n, max_failed) * (1.0 - r);
}

void RunningStats::add(double x) {
  ++n_;
  const double d = x - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (x - mean_);
}

double RunningStats::stddev() const {
  return n_ < 2 ? 0.0 : std::sqrt(m2_ / static_cast<double>(n_ - 1));
}

}  // namespace fdi
