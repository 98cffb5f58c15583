#pragma once
// Detection by redundant sub-group estimates (sec. 3.2). For n sensors the groups are the n
// leave-one-out subsets; for n = 4 these are the triads with w_i = H_i^-1 m_i (eq. 3.2), for
// n >= 5 the subsets of n-1 solved with the pseudo-inverse. A fault is declared when
// max_{i<j} ||w_i - w_j|| > tau (eq. 3.3-3.4).
#include <Eigen/Dense>
#include <vector>

#include "fdi/model/geometry.hpp"

namespace fdi {

class GroupDetector {
 public:
  /// h: all channels; active: which channels take part (empty = all). Needs >= 4 active.
  GroupDetector(const MatrixX3& h, double tau_deg_s, std::vector<bool> active = {});

  /// Statistic max_{i<j} ||w_i - w_j|| for the n filtered measurements m (full length n).
  double statistic(const double* m) const;
  /// Streams one epoch: returns true when statistic > tau. last_statistic() keeps the value.
  bool update(const double* m);
  double last_statistic() const { return last_statistic_; }
  double tau_deg_s() const { return tau_deg_s_; }
  int group_count() const { return static_cast<int>(groups_.size()); }
  /// Channels (0-based) left out of group g.
  int excluded_channel(int g) const { return excluded_[g]; }
  /// Estimate of group g (3-vector) for measurements m.
  Eigen::Vector3d group_estimate(int g, const double* m) const;

 private:
  int n_;
  double tau_deg_s_;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> groups_;  // 3 x n, zero column where excluded
  std::vector<int> excluded_;
  std::vector<double> packed_;  // groups stacked row-major: (3 * groups) x n
  double last_statistic_ = 0.0;
};

}  // namespace fdi
