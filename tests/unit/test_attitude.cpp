// Attitude from body rates (core/simulation/attitude.hpp): exact rotation per step, body-frame
// composition (q <- q * step), the angle between two attitudes.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "fdi/simulation/attitude.hpp"

using namespace fdi;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

}  // namespace

TEST_CASE("attitude: a constant rate about a fixed axis turns by exactly rate * t", "[attitude]") {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 3.0).normalized();
  // coarse and fine steps alike: the step is the exact rotation, not a first-order update
  for (const double dt : {0.1, 1.0 / 120.0}) {
    const double rate = 40.0;  // deg/s
    const long steps = std::lround(2.5 / dt);
    AttitudeIntegrator a(dt);
    for (long k = 0; k < steps; ++k) a.step(rate * axis);
    const double t = static_cast<double>(steps) * dt;
    CHECK(attitude_angle_deg(Eigen::Quaterniond::Identity(), a.attitude()) == Approx(rate * t).epsilon(1e-12));
    // about that axis
    const Eigen::AngleAxisd aa(a.attitude());
    CHECK((aa.axis() - axis).norm() < 1e-12);
    // and it is the same rotation as one step of the whole angle
    const Eigen::Quaterniond whole(Eigen::AngleAxisd(rate * t * kDeg, axis));
    CHECK(attitude_angle_deg(whole, a.attitude()) < 1e-9);
  }
  // past half a turn the angle between attitudes comes back down: 270 deg is 90 deg the other way
  AttitudeIntegrator b(0.01);
  for (int k = 0; k < 300; ++k) b.step(Eigen::Vector3d(0.0, 0.0, 90.0));
  CHECK(attitude_angle_deg(Eigen::Quaterniond::Identity(), b.attitude()) == Approx(90.0).epsilon(1e-9));
}

TEST_CASE("attitude: rates about two body axes compose in the body frame", "[attitude]") {
  // 90 deg about body x, then 90 deg about the NEW body y: the body's x axis ends on the
  // reference's +y (Rx(90) maps -z to +y), its z axis on the reference's +x
  const double dt = 1.0 / 120.0;
  AttitudeIntegrator a(dt);
  for (int k = 0; k < 120; ++k) a.step(Eigen::Vector3d(90.0, 0.0, 0.0));
  for (int k = 0; k < 60; ++k) a.step(Eigen::Vector3d(0.0, 180.0, 0.0));
  const Eigen::Quaterniond& q = a.attitude();
  CHECK((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  CHECK((q * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm() < 1e-12);
  CHECK((q * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  // the two turns together: 120 deg about (1, 1, 1)
  CHECK(attitude_angle_deg(Eigen::Quaterniond::Identity(), q) == Approx(120.0).epsilon(1e-12));
  const Eigen::AngleAxisd aa(q);
  CHECK((aa.axis() - Eigen::Vector3d(1.0, 1.0, 1.0).normalized()).norm() < 1e-12);
}

TEST_CASE("attitude: rotations do not commute", "[attitude]") {
  const double dt = 0.01;
  AttitudeIntegrator xy(dt), yx(dt);
  for (int k = 0; k < 100; ++k) xy.step(Eigen::Vector3d(90.0, 0.0, 0.0));
  for (int k = 0; k < 100; ++k) xy.step(Eigen::Vector3d(0.0, 90.0, 0.0));
  for (int k = 0; k < 100; ++k) yx.step(Eigen::Vector3d(0.0, 90.0, 0.0));
  for (int k = 0; k < 100; ++k) yx.step(Eigen::Vector3d(90.0, 0.0, 0.0));
  // Rx Ry = (1, 1, 1, 1) / 2 and Ry Rx = (1, 1, 1, -1) / 2: 120 deg apart, though each has
  // turned by the same 90 + 90 deg of rate
  CHECK(attitude_angle_deg(xy.attitude(), yx.attitude()) == Approx(120.0).epsilon(1e-12));
  // small turns: the difference is second order, about a * b (rad) for a and b
  AttitudeIntegrator s1(dt), s2(dt);
  for (int k = 0; k < 10; ++k) s1.step(Eigen::Vector3d(10.0, 0.0, 0.0));
  for (int k = 0; k < 10; ++k) s1.step(Eigen::Vector3d(0.0, 10.0, 0.0));
  for (int k = 0; k < 10; ++k) s2.step(Eigen::Vector3d(0.0, 10.0, 0.0));
  for (int k = 0; k < 10; ++k) s2.step(Eigen::Vector3d(10.0, 0.0, 0.0));
  const double a = 1.0 * kDeg;  // each turn: 10 deg/s for 0.1 s
  CHECK(attitude_angle_deg(s1.attitude(), s2.attitude()) * kDeg == Approx(a * a).epsilon(1e-3));
}

TEST_CASE("attitude: a constant bias with no rotation costs b * t", "[attitude]") {
  const double dt = 1.0 / 120.0;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 0.4, -0.5).normalized();
  for (const double b : {0.05, 2.0, 10.0}) {
    AttitudeIntegrator clean(dt), biased(dt);
    for (long k = 0; k < 1200; ++k) {  // 10 s at rest
      clean.step(Eigen::Vector3d::Zero());
      biased.step(b * axis);
      if (k == 119) CHECK(attitude_angle_deg(clean.attitude(), biased.attitude()) == Approx(b * 1.0).epsilon(1e-9));
    }
    CHECK(attitude_angle_deg(clean.attitude(), biased.attitude()) == Approx(b * 10.0).epsilon(1e-9));
    CHECK(attitude_angle_deg(biased.attitude(), clean.attitude()) == Approx(b * 10.0).epsilon(1e-9));
  }
  // while rotating about the bias's axis it still costs b * t (the two rotations commute)
  AttitudeIntegrator clean(dt), biased(dt);
  for (long k = 0; k < 600; ++k) {
    clean.step(Eigen::Vector3d(0.0, 0.0, 50.0));
    biased.step(Eigen::Vector3d(0.0, 0.0, 52.0));
  }
  CHECK(attitude_angle_deg(clean.attitude(), biased.attitude()) == Approx(10.0).epsilon(1e-9));
}

TEST_CASE("attitude: the angle between attitudes and its edge cases", "[attitude]") {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 0)));
  CHECK(attitude_angle_deg(a, a) == 0.0);
  // q and -q are the same attitude
  const Eigen::Quaterniond neg(-a.w(), -a.x(), -a.y(), -a.z());
  CHECK(attitude_angle_deg(a, neg) < 1e-12);
  // a tiny angle stays accurate (acos of w would give 0 here)
  const Eigen::Quaterniond tiny(Eigen::AngleAxisd(1e-9 * kDeg, Eigen::Vector3d::UnitX()));
  CHECK(attitude_angle_deg(Eigen::Quaterniond::Identity(), tiny) == Approx(1e-9).epsilon(1e-6));
  // a zero rate is the identity, exactly
  const Eigen::Quaterniond z = rotation_step(Eigen::Vector3d::Zero(), 0.01);
  CHECK(z.w() == 1.0);
  CHECK(z.vec().norm() == 0.0);
  CHECK_THROWS_AS(AttitudeIntegrator(0.0), std::invalid_argument);
  CHECK_THROWS_AS(AttitudeIntegrator(-1.0), std::invalid_argument);
  CHECK_THROWS_AS(AttitudeIntegrator(std::nan("")), std::invalid_argument);
}
