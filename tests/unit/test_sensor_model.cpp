#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "fdi/model/error.hpp"
#include "fdi/simulation/sensor_model.hpp"
#include "fdi/simulation/statistics.hpp"
#include "fdi/simulation/trajectory.hpp"
#include "fdi/model/units.hpp"

using namespace fdi;

namespace {
SensorSpec spec(double b0, double nu, double eta, double range = 343.0) {
  SensorSpec s;
  s.name = "test";
  s.bias_initial_sigma_deg_s = b0;
  s.noise_sigma_deg_s = nu;
  s.bias_rw_sigma_deg_s = eta;
  s.range_deg_s = range;
  return s;
}
std::vector<double> stream(std::uint64_t seed, long epochs, const SensorSpec& s) {
  SensorArray a(tetrahedral(), std::vector<SensorSpec>(4, s), 0.01, seed);
  std::vector<double> out(static_cast<std::size_t>(4 * epochs));
  Trajectory w;
  w.kind = Trajectory::Kind::thesis_eq_4_1;
  for (long k = 0; k < epochs; ++k) a.sample(k, w.at(0.01 * static_cast<double>(k)), &out[static_cast<std::size_t>(4 * k)]);
  return out;
}
}  // namespace

TEST_CASE("the same seed gives bit-identical streams, another seed does not", "[sensor]") {
  const auto s = spec(1e-3, 1e-3, 1e-4);
  const auto a = stream(42, 1000, s);
  const auto b = stream(42, 1000, s);
  const auto c = stream(43, 1000, s);
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("noise, turn-on bias and random walk have the specified statistics (eq. 2.33-2.34)", "[sensor]") {
  SECTION("white noise sigma_nu, no bias") {
    SensorArray a(tetrahedral(), std::vector<SensorSpec>(4, spec(0, 0.5, 0)), 0.01, 1);
    RunningStats st;
    double m[4];
    for (long k = 0; k < 100000; ++k) {
      a.sample(k, Eigen::Vector3d::Zero(), m);
      st.add(m[2]);
    }
    CHECK(st.mean() == Approx(0.0).margin(0.01));
    CHECK(st.stddev() == Approx(0.5).epsilon(0.01));
  }
  SECTION("turn-on bias: one draw per assembly, sigma_B0 across seeds") {
    RunningStats st;
    for (std::uint64_t seed = 0; seed < 4000; ++seed) {
      SensorArray a(tetrahedral(), std::vector<SensorSpec>(4, spec(2.0, 0, 0)), 0.01, seed);
      double m0[4], m1[4];
      a.sample(0, Eigen::Vector3d::Zero(), m0);
      a.sample(1, Eigen::Vector3d::Zero(), m1);
      CHECK(m0[0] == m1[0]);  // constant without random walk or noise
      st.add(m0[0]);
    }
    CHECK(st.stddev() == Approx(2.0).epsilon(0.05));
  }
  SECTION("random walk: Var(B_k - B_0) = k (sigma_eta dt)^2") {
    const double eta = 3.0;
    RunningStats st;
    const long k_end = 400;
    for (std::uint64_t seed = 0; seed < 3000; ++seed) {
      SensorArray a(tetrahedral(), std::vector<SensorSpec>(4, spec(0, 0, eta)), 0.01, seed);
      double m[4];
      for (long k = 0; k <= k_end; ++k) a.sample(k, Eigen::Vector3d::Zero(), m);
      st.add(m[1]);
    }
    CHECK(st.stddev() == Approx(std::sqrt(static_cast<double>(k_end)) * eta * 0.01).epsilon(0.05));
  }
}

TEST_CASE("the true rate enters through H, and saturation clips at the range", "[sensor]") {
  SensorArray a(tetrahedral(), std::vector<SensorSpec>(4, spec(0, 0, 0, 10.0)), 0.01, 1);
  double m[4];
  const Eigen::Vector3d w(1.0, -2.0, 3.0);
  a.sample(0, w, m);
  const Eigen::Vector4d expect = tetrahedral() * w;
  for (int i = 0; i < 4; ++i) CHECK(m[i] == Approx(expect(i)));
  a.sample(1, Eigen::Vector3d(0, 0, 100.0), m);
  CHECK(m[0] == -10.0);  // sensor 1 is (0, 0, -1)
  CHECK(m[1] == 10.0);
}

TEST_CASE("misalignment is drawn once per assembly and changes the measurement", "[sensor]") {
  auto s = spec(0, 0, 0);
  s.misalignment_sigma_rad = 1e-3;
  SensorArray a(tetrahedral(), std::vector<SensorSpec>(4, s), 0.01, 9);
  double m0[4], m1[4];
  a.sample(0, Eigen::Vector3d(100, 0, 0), m0);
  a.sample(1, Eigen::Vector3d(100, 0, 0), m1);
  CHECK(m0[0] != 0.0);  // sensor 1 is nominally blind to x
  CHECK(std::abs(m0[0]) < 1.0);
  CHECK(m0[0] == m1[0]);
}

TEST_CASE("faults are injected into the raw stream of their channel only", "[sensor]") {
  SensorArray a(tetrahedral(), std::vector<SensorSpec>(4, spec(0, 0, 0)), 0.01, 1);
  FaultSpec f;
  f.type = FaultType::step;
  f.channel = 2;
  f.onset_s = 0.05;
  f.magnitude_deg_s = 0.1;
  a.add_fault(f, 1);
  double m[4];
  a.sample(4, Eigen::Vector3d::Zero(), m);
  CHECK(m[2] == 0.0);
  a.sample(5, Eigen::Vector3d::Zero(), m);
  CHECK(m[2] == Approx(0.1));
  CHECK(m[0] == 0.0);
  f.channel = 7;
  CHECK_THROWS_AS(a.add_fault(f, 1), ModelError);
}

TEST_CASE("sensor specs are validated", "[sensor]") {
  CHECK_THROWS_AS(validate_sensor_spec(spec(-1, 0, 0)), ModelError);
  CHECK_THROWS_AS(validate_sensor_spec(spec(0, 0, 0, 0.0)), ModelError);
  CHECK_NOTHROW(validate_sensor_spec(spec(units::deg_h_to_deg_s(0.01), 0, 0)));
  CHECK(units::deg_h_to_deg_s(36.0) == Approx(0.01));
}
