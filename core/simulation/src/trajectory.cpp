#include "fdi/simulation/trajectory.hpp"

#include <cmath>

namespace fdi {

Eigen::Vector3d Trajectory::at(double t_s) const {
  switch (kind) {
    case Kind::zero:
      return Eigen::Vector3d::Zero();
    case Kind::constant:
      return constant_deg_s;
    case Kind::thesis_eq_4_1:  // eq. 4.1, deg/s
      return {3.0 * std::sin(0.01 * t_s) + 1.0 * std::cos(0.04 * t_s),
              1.0 * std::cos(0.01 * t_s) + 2.0 * std::sin(0.08 * t_s),
              4.0 * std::sin(0.1 * t_s) + 3.0 * std::sin(0.02 * t_s)};
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace fdi
