#pragma once
// Attitude from body rates: what an angular-rate error costs once it is integrated
// (docs/results/attitude_cost.md). A unit quaternion maps body vectors to the reference frame;
// body rates move it by q <- q * exp(w dt / 2), the exact rotation of a rate held constant over
// the step, so a constant rate about a fixed axis gives exactly rate * t whatever dt.
// Pure: no state beyond the attitude.
#include <Eigen/Geometry>

namespace fdi {

/// The rotation of a body rate (deg/s) held for dt_s: angle |w| dt about w / |w|.
Eigen::Quaterniond rotation_step(const Eigen::Vector3d& rate_deg_s, double dt_s);

/// The angle (deg, in [0, 180]) of the rotation that takes attitude a to attitude b.
double attitude_angle_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// Integrates body rates (deg/s) sampled every dt_s, starting at the identity.
class AttitudeIntegrator {
 public:
  /// Throws std::invalid_argument unless dt_s > 0.
  explicit AttitudeIntegrator(double dt_s);
  void reset() { q_ = Eigen::Quaterniond::Identity(); }
  /// One step: the rate held over dt_s (body frame).
  void step(const Eigen::Vector3d& rate_deg_s);
  const Eigen::Quaterniond& attitude() const { return q_; }
  double dt_s() const { return dt_s_; }

 private:
  double dt_s_;
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
};

}  // namespace fdi
