#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "fdi/runtime/detection.hpp"
#include "fdi/model/error.hpp"

using namespace fdi;

namespace {
std::vector<double> measure(const MatrixX3& h, const Eigen::Vector3d& w) {
  const Eigen::VectorXd m = h * w;
  return std::vector<double>(m.data(), m.data() + m.size());
}
}  // namespace

TEST_CASE("consistent measurements give a zero statistic", "[detection]") {
  const MatrixX3 h = GENERATE(tetrahedral(), class_i_cone(5), orthogonal_plus_skew(), class_i_cone(6));
  GroupDetector d(h, 1e-5);
  const auto m = measure(h, Eigen::Vector3d(3.0, -1.0, 4.0));
  CHECK(d.statistic(m.data()) < 1e-13);
  CHECK_FALSE(d.update(m.data()));
  CHECK(d.group_count() == h.rows());
}

TEST_CASE("4 mains: triads w_i = H_i^-1 m_i; a fault in sensor k leaves triad k exact (eq. 3.2-3.4)", "[detection]") {
  const MatrixX3 h = tetrahedral();
  GroupDetector d(h, 1e-4);
  const Eigen::Vector3d w(0.2, 0.1, -0.3);
  std::vector<double> stats;
  for (int k = 0; k < 4; ++k) {
    auto m = measure(h, w);
    m[k] += 1e-3;
    // the group without sensor k still sees the true rate
    for (int g = 0; g < 4; ++g) {
      const double err = (d.group_estimate(g, m.data()) - w).norm();
      if (d.excluded_channel(g) == k) CHECK(err < 1e-12);
      else CHECK(err > 1e-4);
    }
    stats.push_back(d.statistic(m.data()));
    CHECK(d.update(m.data()));  // 1e-3 fault >> tau
  }
  // the regular tetrahedron is symmetric: the same gain for every sensor
  for (double s : stats) CHECK(s == Approx(stats[0]).epsilon(1e-9));
  // the statistic is linear in the fault and a little larger than it
  auto m = measure(h, w);
  m[0] += 2e-3;
  CHECK(d.statistic(m.data()) == Approx(2.0 * stats[0]).epsilon(1e-9));
  CHECK(stats[0] / 1e-3 > 1.0);
  CHECK(stats[0] / 1e-3 < 1.5);
}

TEST_CASE("5 mains: leave-one-out groups of 4 with the pseudo-inverse", "[detection]") {
  const MatrixX3 h = class_i_cone(5);
  GroupDetector d(h, 1e-4);
  auto m = measure(h, Eigen::Vector3d(1, 2, 3));
  m[3] += 5e-4;
  for (int g = 0; g < 5; ++g) {
    const double err = (d.group_estimate(g, m.data()) - Eigen::Vector3d(1, 2, 3)).norm();
    if (d.excluded_channel(g) == 3) CHECK(err < 1e-12);
  }
  CHECK(d.update(m.data()));
  CHECK(d.last_statistic() > 1e-4);
}

TEST_CASE("detection on a subset: recovery keeps 4 of 5 channels", "[detection]") {
  const MatrixX3 h = class_i_cone(5);
  GroupDetector d(h, 1e-4, {true, true, false, true, true});
  CHECK(d.group_count() == 4);
  auto m = measure(h, Eigen::Vector3d(1, 0, 0));
  m[2] += 1.0;  // the excluded channel cannot raise an alarm
  CHECK(d.statistic(m.data()) < 1e-12);
  CHECK_THROWS_AS(GroupDetector(h, 1e-4, {true, true, false, false, true}), ModelError);
  CHECK_THROWS_AS(GroupDetector(h, -1.0), ModelError);
}

TEST_CASE("the threshold is strict: alarm when the statistic exceeds tau (eq. 3.4)", "[detection]") {
  const MatrixX3 h = tetrahedral();
  auto m = measure(h, Eigen::Vector3d::Zero());
  m[1] = 1e-4;
  const double stat = GroupDetector(h, 0.0).statistic(m.data());
  CHECK_FALSE(GroupDetector(h, stat).update(m.data()));
  CHECK(GroupDetector(h, stat * (1 - 1e-12)).update(m.data()));
}
