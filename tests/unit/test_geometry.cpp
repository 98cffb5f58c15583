#include <catch2/catch.hpp>
#include <cmath>

#include "fdi/model/error.hpp"
#include "fdi/model/geometry.hpp"

using namespace fdi;
using Catch::Matchers::Contains;

TEST_CASE("GDOP of the thesis's reference geometries", "[geometry]") {
  SECTION("tetrahedron of eq. 2.45: 1.5") { CHECK(gdop(tetrahedral()) == Approx(1.5).epsilon(1e-12)); }
  SECTION("3 orthogonal + 1 skew: sqrt(2.5) ~ 1.581") {
    CHECK(gdop(orthogonal_plus_skew()) == Approx(std::sqrt(2.5)).epsilon(1e-12));
    CHECK(gdop(orthogonal_plus_skew()) == Approx(1.581).margin(5e-4));
  }
  SECTION("Class I cones reach the minimum 3/sqrt(n) (eq. 2.48, table 2.2)") {
    const int n = GENERATE(3, 4, 5, 6);
    CHECK(gdop(class_i_cone(n)) == Approx(3.0 / std::sqrt(n)).epsilon(1e-12));
  }
  SECTION("Class II cones reach it too") {
    const int n = GENERATE(4, 5, 6);
    CHECK(gdop(class_ii_cone(n)) == Approx(3.0 / std::sqrt(n)).epsilon(1e-12));
  }
  SECTION("table 2.2's printed minima, to its 2 decimals") {
    CHECK(std::round(gdop(class_i_cone(3)) * 100) / 100 == Approx(1.73));
    CHECK(std::round(gdop(class_i_cone(4)) * 100) / 100 == Approx(1.50));
    CHECK(std::round(gdop(class_i_cone(5)) * 100) / 100 == Approx(1.34));
    CHECK(std::round(gdop(class_i_cone(6)) * 100) / 100 == Approx(1.22));
  }
}

TEST_CASE("the tetrahedron is Class II with alpha = 70.529 deg", "[geometry]") {
  const MatrixX3 h = tetrahedral();
  for (int i = 0; i < 4; ++i) CHECK(h.row(i).norm() == Approx(1.0).epsilon(1e-14));
  // angle between sensor 1's axis (0,0,-1) reversed and every other axis
  for (int i = 1; i < 4; ++i) CHECK(std::acos(h.row(i).dot(-h.row(0))) * 180 / M_PI == Approx(70.529).margin(1e-3));
}

TEST_CASE("pseudo-inverse and WGDOP", "[geometry]") {
  const MatrixX3 h = class_i_cone(5);
  const auto pinv = pseudo_inverse(h);
  CHECK((pinv * h - Eigen::Matrix3d::Identity()).norm() < 1e-12);  // H+ H = I
  // equal weights w scale WGDOP by 1/sqrt(w); unequal weights favour the precise sensors
  CHECK(wgdop(h, Eigen::VectorXd::Constant(5, 4.0)) == Approx(gdop(h) / 2.0).epsilon(1e-12));
  Eigen::VectorXd w = Eigen::VectorXd::Ones(5);
  w(4) = 1e-4;  // a 5th sensor 100x noisier
  CHECK(wgdop(h, w) > gdop(h));
  CHECK(condition_number(Eigen::Matrix3d::Identity()) == Approx(1.0));
}

TEST_CASE("geometry validation names the sensors at fault", "[geometry]") {
  SECTION("x as a 5th axis makes sensors 1, 4 and 5 coplanar (digest sec. 2)") {
    MatrixX3 h(5, 3);
    h.topRows(4) = tetrahedral();
    h.row(4) << 1, 0, 0;
    const auto problems = geometry_problems(h);
    REQUIRE(!problems.empty());
    CHECK(problems.front().sensors == std::vector<int>{1, 4, 5});
    CHECK_THROWS_WITH(validate_geometry(h), Contains("sensors 1, 4 and 5 are coplanar"));
  }
  SECTION("z as a 5th axis is collinear with sensor 1: every triad with both is singular") {
    MatrixX3 h(5, 3);
    h.topRows(4) = tetrahedral();
    h.row(4) << 0, 0, 1;
    CHECK(geometry_problems(h).size() == 3);  // {1,2,5}, {1,3,5}, {1,4,5}
  }
  SECTION("four axes in one plane are rank-deficient") {
    MatrixX3 h(4, 3);
    const double c = std::sqrt(0.5);
    h << 1, 0, 0, 0, 1, 0, c, c, 0, c, -c, 0;
    CHECK_THROWS_WITH(validate_geometry(h), Contains("rank-deficient"));
  }
  SECTION("a row that is not a unit vector") {
    MatrixX3 h = tetrahedral();
    h.row(2) *= 1.2;
    CHECK_THROWS_WITH(validate_geometry(h), Contains("sensor 3 axis has norm"));
  }
  SECTION("valid geometries pass") {
    CHECK_NOTHROW(validate_geometry(tetrahedral()));
    CHECK_NOTHROW(validate_geometry(class_i_cone(5)));
    CHECK_NOTHROW(validate_geometry(orthogonal_plus_skew()));
  }
  CHECK_THROWS_AS(class_i_cone(2), ModelError);
}
