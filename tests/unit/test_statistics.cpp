#include <catch2/catch.hpp>
#include <cmath>

#include "fdi/simulation/statistics.hpp"

using namespace fdi;

TEST_CASE("Clopper-Pearson intervals (eq. 3.9-3.11)", "[statistics]") {
  SECTION("0/300: (0, 1 - 0.025^(1/300)) = (0, 1.22 %)") {
    const auto ci = clopper_pearson(0, 300);
    CHECK(ci.low == 0.0);
    CHECK(ci.high == Approx(1.0 - std::pow(0.025, 1.0 / 300)));
    CHECK(ci.high * 100 == Approx(1.22).margin(0.005));
  }
  SECTION("13/300: (2.33, 7.30) %") {
    const auto ci = clopper_pearson(13, 300);
    CHECK(ci.low * 100 == Approx(2.33).margin(0.005));
    CHECK(ci.high * 100 == Approx(7.30).margin(0.005));
  }
  SECTION("300/300: (98.78, 100) %") {
    const auto ci = clopper_pearson(300, 300);
    CHECK(ci.low * 100 == Approx(98.78).margin(0.005));
    CHECK(ci.high == 1.0);
  }
  SECTION("46/300, the interval the thesis prints in A.1: (11.45, 19.92) %") {
    const auto ci = clopper_pearson(46, 300);
    CHECK(ci.low * 100 == Approx(11.45).margin(0.005));
    CHECK(ci.high * 100 == Approx(19.92).margin(0.005));
  }
  SECTION("1/300 and 299/300 are mirror images") {
    const auto a = clopper_pearson(1, 300);
    const auto b = clopper_pearson(299, 300);
    CHECK(a.low == Approx(1.0 - b.high).margin(1e-12));
    CHECK(a.high == Approx(1.0 - b.low).margin(1e-12));
    CHECK(a.low * 100 == Approx(0.01).margin(0.005));
    CHECK(a.high * 100 == Approx(1.84).margin(0.005));
  }
  CHECK_THROWS(clopper_pearson(4, 3));
}

TEST_CASE("reliability formulas of sec. 4.7", "[statistics]") {
  for (double lt = 0.0; lt <= 3.0; lt += 0.1) {
    const double r = std::exp(-lt);
    CHECK(reliability_r4(r) == Approx(std::exp(-4 * lt)));            // eq. 4.4
    CHECK(reliability_r5(r) == Approx(reliability_r5aux(r)).margin(1e-15));  // R5 = R5aux
    CHECK(reliability_r5(r) == Approx(5 * std::pow(r, 4) - 4 * std::pow(r, 5)));
    CHECK(reliability_r5(r) >= reliability_r4(r) - 1e-15);
    const double rcl = reliability_cluster(r);
    CHECK(rcl >= 0.0);
    CHECK(rcl <= 1.0 + 1e-12);
    CHECK(reliability_r5cl(r) == Approx(std::pow(r, 4) + 4 * std::pow(r, 3) * rcl * (1 - r)));  // eq. 4.7
  }
  CHECK(reliability_cluster(1.0) == Approx(1.0));
  // eq. 4.8 by hand at R = 0.9: sum_{k<=4} C(12,k) 0.9^(12-k) 0.1^k
  const double c[] = {1, 12, 66, 220, 495};
  double expect = 0;
  for (int k = 0; k <= 4; ++k) expect += c[k] * std::pow(0.9, 12 - k) * std::pow(0.1, k);
  CHECK(reliability_cluster(0.9) == Approx(expect));
  CHECK(reliability_cluster(0.5, 12, 12) == Approx(1.0));
}

TEST_CASE("running mean and sample standard deviation", "[statistics]") {
  RunningStats s;
  for (double x : {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}) s.add(x);
  CHECK(s.count() == 8);
  CHECK(s.mean() == Approx(5.0));
  CHECK(s.stddev() == Approx(std::sqrt(32.0 / 7.0)));
  RunningStats one;
  one.add(3.0);
  CHECK(one.stddev() == 0.0);
}
