#pragma once
// Whitened parity space of a redundant set of single-axis sensors with heterogeneous noise:
// groundwork for the noise-weighted strategy of issue 5 (beyond the thesis, whose rules
// compare triad estimates in deg/s and ignore that the 5th sensor is 100x noisier).
//
//   m = H w + e,  e ~ N(0, diag(sigma^2))       (n channels, mains and helpers alike)
//   m~ = diag(1/sigma) m,  H~ = diag(1/sigma) H  (whitened: unit noise on every channel)
//   V: (n-3) x n, orthonormal rows, V H~ = 0     (left null space of H~)
//   p = V m~ ~ N(0, I_{n-3}) when healthy        -> chi-square detection with n-3 dof
//   a fault of size b in channel j adds b s_j, s_j = V e_j / sigma_j (its signature)
//   GLR for "fault in j": max_b over the likelihood = (s_j . p)^2 / |s_j|^2, b^ = s_j . p / |s_j|^2
#include <utility>
#include <vector>

#include "fdi/geometry.hpp"

namespace fdi {

class ParitySpace {
 public:
  /// h: n x 3 (n >= 4), sigma: n white-noise sigmas (> 0), in the channels' unit.
  ParitySpace(const MatrixX3& h, std::vector<double> sigma);

  int channels() const { return static_cast<int>(sigma_.size()); }
  int dof() const { return channels() - 3; }
  const Eigen::MatrixXd& basis() const { return v_; }            // V, (n-3) x n
  const Eigen::MatrixXd& signatures() const { return s_; }       // s_j as columns, (n-3) x n
  /// p = V diag(1/sigma) m for the n measurements m.
  Eigen::VectorXd parity(const double* m) const;
  /// Per channel: the GLR statistic of "fault in channel j" and the estimated fault size.
  void glr(const Eigen::VectorXd& p, Eigen::VectorXd& statistic, Eigen::VectorXd& magnitude) const;
  /// Pairs of channels whose signatures are parallel: a fault in one cannot be told from a
  /// fault in the other (e.g. every pair of a 4-sensor set: 1 dof).
  std::vector<std::pair<int, int>> ambiguous_pairs(double tolerance = 1e-9) const;

 private:
  std::vector<double> sigma_;
  Eigen::MatrixXd v_;
  Eigen::MatrixXd s_;
  Eigen::VectorXd s_norm2_;
};

/// Threshold T with P(chi2_dof > T) = false_alarm_probability (Boost.Math quantile).
double chi_square_threshold(int dof, double false_alarm_probability);
/// Per-test false-alarm probability for a budget of alarms per hour at a test rate [Hz].
double per_test_probability(double false_alarms_per_hour, double tests_per_second);

/// Time-averaged chi-square test on the parity vector: the mean of the last `window` parity
/// vectors, scaled, is N(0, I) when healthy, so window * |mean|^2 ~ chi2(dof).
class ParityDetector {
 public:
  ParityDetector(int dof, int window, double threshold);
  /// Streams one parity vector; true when the statistic exceeds the threshold.
  bool update(const Eigen::VectorXd& p);
  double statistic() const { return statistic_; }
  double threshold() const { return threshold_; }
  bool full() const { return count_ >= window_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  void reset();

 private:
  int dof_, window_;
  double threshold_;
  std::vector<Eigen::VectorXd> ring_;
  Eigen::VectorXd sum_, mean_;
  int next_ = 0, count_ = 0;
  double statistic_ = 0.0;
};

}  // namespace fdi
