#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <vector>

#include "fdi/runtime/filters.hpp"

using namespace fdi;

TEST_CASE("z-scores of the Russeaw example (sec. 2.4.1.1)", "[filters]") {
  const double sample[] = {5.59, 5.66, 5.63, 55.7, 5.60};
  CHECK(median_of(sample, 5) == Approx(5.63));
  // MAD = 0.03, S = 1.483 * 0.03 = 0.04449 (the thesis rounds S to 0.0445)
  CHECK(mad_scale(sample, 5) == Approx(0.04449).epsilon(1e-9));
  const double expected[] = {-0.90, 0.67, 0.00, 1125.17, -0.67};
  for (int i = 0; i < 5; ++i) {
    const double z = robust_z_score(sample[i], sample, 5);
    if (i == 3) {
      CHECK(z == Approx(expected[i]).epsilon(3e-4));  // 1125.42 with the unrounded S
    } else {
      CHECK(z == Approx(expected[i]).margin(0.005));
    }
  }
}

TEST_CASE("recursive median filter removes a spike and leaves clean data alone", "[filters]") {
  RecursiveMedianFilter f(3, 1.0);
  CHECK(f.delay_samples() == 1);
  const std::vector<double> x = {1.0, 1.1, 1.2, 9.0, 1.4, 1.5, 1.6};  // spike at index 3
  std::vector<double> y;
  for (double v : x) {
    double out = 0.0;
    if (f.push(v, out)) y.push_back(out);
  }
  REQUIRE(y.size() == x.size() - 1);  // the last sample still waits for its future
  CHECK(y[0] == 1.0);                  // no filtered past yet: passes through
  CHECK(y[1] == Approx(1.1));          // monotone window: the centre is the median, kept
  CHECK(y[2] == Approx(1.2));
  CHECK(y[3] == Approx(1.4));          // spike replaced by median{1.2, 9.0, 1.4}
  CHECK(y[4] == Approx(1.4));          // |1.4 - 1.4| = 0: kept
  CHECK(y[5] == Approx(1.5));
}

TEST_CASE("triangular moving average: weights, delay and frequency response", "[filters]") {
  SECTION("m = 2 gives (1 2 3 2 1)/9 (eq. 2.72-2.73)") {
    TriangularMovingAverage f(2);
    const std::vector<double> expect = {1 / 9.0, 2 / 9.0, 3 / 9.0, 2 / 9.0, 1 / 9.0};
    REQUIRE(f.weights().size() == 5);
    for (int i = 0; i < 5; ++i) CHECK(f.weights()[i] == Approx(expect[i]));
  }
  SECTION("an impulse comes out m samples late, shaped by the weights") {
    const int m = GENERATE(1, 2, 3);
    TriangularMovingAverage f(m);
    CHECK(f.delay_samples() == m);
    std::vector<double> out_at(40, 0.0);
    int produced = 0;
    for (int k = 0; k < 40; ++k) {
      double y = 0.0;
      if (f.push(k == 10 ? 1.0 : 0.0, y)) {
        out_at[k] = y;
        ++produced;
      }
    }
    CHECK(produced == 40 - 2 * m);
    // push k emits the average centred on sample k - m; the peak (weight of the centre)
    // therefore appears on push 10 + m
    int peak = 0;
    for (int k = 0; k < 40; ++k)
      if (out_at[k] > out_at[peak]) peak = k;
    CHECK(peak == 10 + m);
    CHECK(out_at[peak] == Approx((m + 1.0) / ((m + 1.0) * (m + 1.0))));
  }
  SECTION("eq. 2.74 equals the DFT of the weights") {
    const int m = GENERATE(1, 2, 3, 4);
    TriangularMovingAverage f(m);
    for (double omega = 0.0; omega <= M_PI; omega += M_PI / 16) {
      std::complex<double> dft = 0.0;
      for (int k = -m; k <= m; ++k) dft += f.weights()[k + m] * std::exp(std::complex<double>(0, -omega * k));
      CHECK(dft.imag() == Approx(0.0).margin(1e-12));  // symmetric filter: zero phase
      CHECK(triangular_response(m, omega) == Approx(dft.real()).margin(1e-12));
    }
    CHECK(triangular_response(m, 0.0) == Approx(1.0));  // unit DC gain
  }
}

TEST_CASE("median then moving average: total delay (l-1)/2 + m", "[filters]") {
  FilterSpec spec;  // l = 3, m = 2
  ChannelFilter chain(spec);
  CHECK(chain.delay_samples() == 3);
  // A unit step at sample 50 on a flat signal: output of push k is the estimate of sample
  // k - 3. The median passes the step (2 of 3 in the window) and the average ramps it in.
  std::vector<double> y(100, -1.0);
  for (int k = 0; k < 100; ++k) {
    double out = 0.0;
    if (chain.push(k >= 50 ? 1.0 : 0.0, out)) y[k] = out;
  }
  CHECK(y[4] == -1.0);             // warm-up: 2m + (l-1)/2 samples before the first output
  CHECK(y[5] == Approx(0.0));
  CHECK(y[50] == Approx(0.0));     // the step has not reached the output yet
  CHECK(y[51] == Approx(1 / 9.0));  // first trace one sample after onset
  CHECK(y[52] == Approx(3 / 9.0));
  CHECK(y[53] == Approx(6 / 9.0));  // centre sample = onset: 3 samples late
  CHECK(y[55] == Approx(1.0));
  ChannelFilter l5({5, 1.0, 3});
  CHECK(l5.delay_samples() == 5);
  CHECK_THROWS(ChannelFilter({4, 1.0, 2}));
}

TEST_CASE("a wider median window (l = 5) also removes spikes", "[filters]") {
  RecursiveMedianFilter f(5, 2.5);
  CHECK(f.delay_samples() == 2);
  std::vector<double> y;
  const std::vector<double> x = {0.0, 0.1, -0.1, 0.05, 5.0, 0.0, -0.05, 0.1, 0.0};
  for (double v : x) {
    double out = 0.0;
    if (f.push(v, out)) y.push_back(out);
  }
  REQUIRE(y.size() == x.size() - 2);
  // window {y2, y3, x4, x5, x6} = {-0.1, 0.05, 5.0, 0.0, -0.05}: the spike becomes its median 0
  CHECK(y[4] == Approx(0.0).margin(1e-15));
  CHECK(y[3] == Approx(0.05));  // an ordinary sample is kept
  for (std::size_t i = 0; i < y.size(); ++i) CHECK(std::abs(y[i]) <= 0.1);
}
