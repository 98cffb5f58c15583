#pragma once
#include <Eigen/Dense>

namespace fdi {

/// The true vector quantity w(t) fed to the sensor model.
struct Trajectory {
  enum class Kind { zero, constant, thesis_eq_4_1 };
  Kind kind = Kind::zero;
  Eigen::Vector3d constant_deg_s = Eigen::Vector3d::Zero();

  Eigen::Vector3d at(double t_s) const;
};

}  // namespace fdi
