#pragma once
// Whitened parity space of a redundant set of single-axis sensors with heterogeneous noise:
// groundwork for the noise-weighted strategy parity_glr (docs/parity.md; beyond the thesis, whose rules
// compare triad estimates in deg/s and ignore that the 5th sensor is 100x noisier).
//
//   m = H w + e,  e ~ N(0, diag(sigma^2))       (n channels, mains and helpers alike)
//   m~ = diag(1/sigma) m,  H~ = diag(1/sigma) H  (whitened: unit noise on every channel)
//   V: (n-3) x n, orthonormal rows, V H~ = 0     (left null space of H~)
//   p = V m~ ~ N(0, I_{n-3}) when healthy        -> chi-square detection with n-3 dof
//   a fault of size b in channel j adds b s_j, s_j = V e_j / sigma_j (its signature)
//   GLR for "fault in j": max_b over the likelihood = (s_j . p)^2 / |s_j|^2, b^ = s_j . p / |s_j|^2
#include <cstdint>
#include <utility>
#include <vector>

#include "fdi/model/fault_estimate.hpp"
#include "fdi/model/geometry.hpp"

namespace fdi {

class ParitySpace {
 public:
  /// h: n x 3 (n >= 4), sigma: n white-noise sigmas (> 0), in the channels' unit.
  ParitySpace(const MatrixX3& h, std::vector<double> sigma);

  int channels() const { return static_cast<int>(sigma_.size()); }
  int dof() const { return channels() - 3; }
  const Eigen::MatrixXd& basis() const { return v_; }            // V, (n-3) x n
  const Eigen::MatrixXd& signatures() const { return s_; }       // s_j as columns, (n-3) x n: p = S m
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
  /// Streams one parity vector; true when the statistic (over the window, or over what has
  /// come so far while it fills) exceeds the threshold.
  bool update(const Eigen::VectorXd& p);
  double statistic() const { return statistic_; }
  double threshold() const { return threshold_; }
  bool full() const { return count_ >= window_; }
  int count() const { return count_; }                    // vectors in the window so far
  const Eigen::VectorXd& mean() const { return mean_; }   // their mean, per component
  /// The i-th newest vector of the window (1 = this epoch's), 1 <= i <= count().
  const Eigen::VectorXd& newest(int i) const {
    return ring_[static_cast<std::size_t>((next_ - i + window_) % window_)];
  }
  void reset();

 private:
  int dof_, window_;
  double threshold_;
  std::vector<Eigen::VectorXd> ring_;
  Eigen::VectorXd sum_, mean_;
  int next_ = 0, count_ = 0;
  double statistic_ = 0.0;
};

/// The parity vector's offset while healthy: every channel's bias (the aux's turn-on bias, as
/// large as its noise, among them) seen through V diag(1/sigma), estimated online and
/// subtracted before detection and isolation. A growing average (the calibration) that turns
/// into an exponential one of time constant `memory_epochs`, to follow the biases' random
/// walks; with the variance of its error per whitened component (1/n while it grows).
class ParityOffset {
 public:
  void reset(int dof, double memory_epochs);
  void update(const Eigen::VectorXd& p);  // one healthy epoch
  /// The same biases seen through a new parity basis (the whitening changed): the offset is
  /// replaced, its history (count, error variance) kept.
  void rebase(const Eigen::VectorXd& offset) { offset_ = offset; }
  long samples() const { return n_; }
  const Eigen::VectorXd& offset() const { return offset_; }
  double error_variance() const { return var_; }

 private:
  Eigen::VectorXd offset_;
  double gain_min_ = 1e-3;
  double var_ = 0.0;
  long n_ = 0;
};


/// Sums of the parity vectors q_k since a fault's onset (offset removed) from which any
/// channel's fault history can be fitted: per sample, channel j's fault size is
/// b_k = u_j . q_k with u_j = s_j / |s_j|^2 and variance 1 / |s_j|^2 when healthy (the GLR
/// estimate of ParitySpace::glr for one sample). Fitting b_k = c0 + c1 t by least squares
/// tells a step (c1 ~ 0) from a ramp (c1 significant), and the residual variance against
/// 1 / |s_j|^2 a noise increase (residual ratio >> 1 with an insignificant mean); a
/// single sample holding most of the excess energy is a spike.
class FaultEvidence {
 public:
  void reset(int dof, long onset_k, double dt_s);
  void add(const Eigen::VectorXd& q);  // the next epoch's parity vector, in order
  long samples() const { return n_; }
  long onset_k() const { return onset_k_; }
  const Eigen::VectorXd& sum() const { return sq_; }  // sum of q since the onset
  /// Classifies channel j's fault with signature s_j. `transient`: the detection test is no
  /// longer firing although the fault state holds (a spike that has passed); `stuck`: the
  /// channel's raw output has stopped changing.
  FaultEstimate classify(const Eigen::VectorXd& signature, bool transient, bool stuck) const;

 private:
  long n_ = 0, onset_k_ = -1;
  double dt_s_ = 0.01;
  double t1_ = 0.0, t2_ = 0.0;  // sum t, sum t^2 (t from the onset, s)
  Eigen::VectorXd sq_, stq_;     // sum q, sum t q
  Eigen::MatrixXd sqq_;          // sum q q^T
  Eigen::VectorXd qmax_;         // the sample of largest |q| (a spike's)
  double qmax2_ = -1.0;
};

}  // namespace fdi
