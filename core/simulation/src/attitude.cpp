#include "fdi/simulation/attitude.hpp"

#include <cmath>
#include <stdexcept>

namespace fdi {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
}  // namespace

Eigen::Quaterniond rotation_step(const Eigen::Vector3d& rate_deg_s, double dt_s) {
  const Eigen::Vector3d phi = rate_deg_s * (kDegToRad * dt_s);  // rotation vector (rad)
  const double angle = phi.norm();
  // sin(angle / 2) / angle, by its series near 0 (no 0 / 0, and exact to rounding there)
  const double k = angle > 1e-6 ? std::sin(0.5 * angle) / angle : 0.5 - angle * angle / 48.0;
  return Eigen::Quaterniond(std::cos(0.5 * angle), k * phi.x(), k * phi.y(), k * phi.z());
}

double attitude_angle_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.conjugate() * b;
  // atan2 keeps small angles accurate (acos of w does not); |w|: q and -q are one attitude
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w())) * kRadToDeg;
}

AttitudeIntegrator::AttitudeIntegrator(double dt_s) : dt_s_(dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("attitude integration needs a step dt_s > 0");
}

void AttitudeIntegrator::step(const Eigen::Vector3d& rate_deg_s) {
  q_ = q_ * rotation_step(rate_deg_s, dt_s_);
  q_.normalize();  // rounding only: each factor is a unit quaternion
}

}  // namespace fdi
