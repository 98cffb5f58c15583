#include "fdi/runtime/detection.hpp"

#include <cmath>

#include <Eigen/SVD>

#include "fdi/model/error.hpp"

namespace fdi {

GroupDetector::GroupDetector(const MatrixX3& h, double tau_deg_s, std::vector<bool> active)
    : n_(static_cast<int>(h.rows())), tau_deg_s_(tau_deg_s) {
  if (active.empty()) active.assign(n_, true);
  if (static_cast<int>(active.size()) != n_) throw ModelError("detector: active mask size differs from H");
  std::vector<int> on;
  for (int i = 0; i < n_; ++i)
    if (active[i]) on.push_back(i);
  if (on.size() < 4)
    throw ModelError("detection needs at least 4 active channels, got " + std::to_string(on.size()));
  if (on.size() > 32) throw ModelError("detection supports at most 32 channels per group");
  if (!(tau_deg_s >= 0.0)) throw ModelError("detection tolerance tau must be >= 0");
  // One group per left-out active channel (eq. 3.2 for n = 4; pseudo-inverse for n >= 5).
  for (int out : on) {
    MatrixX3 sub(static_cast<long>(on.size()) - 1, 3);
    std::vector<int> cols;
    int r = 0;
    for (int i : on) {
      if (i == out) continue;
      sub.row(r++) = h.row(i);
      cols.push_back(i);
    }
    // each left-out group must estimate the vector: rank 3 (for 4 sensors, the triad rule;
    // co-aligned 3-axis units have coplanar triads and are still fine here)
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(sub);
    if (svd.singularValues()(2) < 1e-6 * svd.singularValues()(0))
      throw ModelError("detection: without channel " + std::to_string(out + 1) + " the others do not span 3 dimensions");
    const Eigen::Matrix<double, 3, Eigen::Dynamic> pinv = pseudo_inverse(sub);
    Eigen::Matrix<double, 3, Eigen::Dynamic> full = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n_);
    for (int c = 0; c < static_cast<int>(cols.size()); ++c) full.col(cols[c]) = pinv.col(c);
    groups_.push_back(full);
    excluded_.push_back(out);
  }
  packed_.resize(groups_.size() * 3 * n_);
  for (std::size_t g = 0; g < groups_.size(); ++g)
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < n_; ++c) packed_[(g * 3 + row) * n_ + c] = groups_[g](row, c);
}

Eigen::Vector3d GroupDetector::group_estimate(int g, const double* m) const {
  return groups_[g] * Eigen::Map<const Eigen::VectorXd>(m, n_);
}

double GroupDetector::statistic(const double* m) const {
  const int groups = static_cast<int>(groups_.size());
  constexpr int kMaxGroups = 32;
  double est[3 * kMaxGroups];
  const int g_lim = groups < kMaxGroups ? groups : kMaxGroups;
  for (int r = 0; r < 3 * g_lim; ++r) {
    const double* row = &packed_[static_cast<std::size_t>(r) * n_];
    double acc = 0.0;
    for (int c = 0; c < n_; ++c) acc += row[c] * m[c];
    est[r] = acc;
  }
  double max_sq = 0.0;
  for (int i = 0; i < g_lim; ++i)
    for (int j = i + 1; j < g_lim; ++j) {
      const double dx = est[3 * i] - est[3 * j];
      const double dy = est[3 * i + 1] - est[3 * j + 1];
      const double dz = est[3 * i + 2] - est[3 * j + 2];
      const double sq = dx * dx + dy * dy + dz * dz;  // eq. 3.3, squared
      if (sq > max_sq) max_sq = sq;
    }
  return std::sqrt(max_sq);
}

bool GroupDetector::update(const double* m) {
  last_statistic_ = statistic(m);
  return last_statistic_ > tau_deg_s_;  // eq. 3.4
}

}  // namespace fdi
