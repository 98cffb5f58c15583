#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "fdi/model/error.hpp"
#include "fdi/runtime/parity.hpp"
#include "fdi/simulation/rng.hpp"
#include "fdi/simulation/statistics.hpp"

using namespace fdi;

namespace {
// 4 tetrahedral mains (EG-1300 noise) + the aux axis of configs/groups/aux_sensor.yaml (EG-120)
MatrixX3 aux_geometry() {
  MatrixX3 h(5, 3);
  h.topRows(4) = tetrahedral();
  h.row(4) << 0.542227, -0.320965, 0.776512;
  return h;
}
const std::vector<double> kSigma{2.78e-6, 2.78e-6, 2.78e-6, 2.78e-6, 2.78e-4};
}  // namespace

TEST_CASE("the whitened parity basis annihilates H and is orthonormal", "[parity]") {
  const MatrixX3 h = aux_geometry();
  const ParitySpace ps(h, kSigma);
  REQUIRE(ps.dof() == 2);
  Eigen::MatrixXd hw(5, 3);
  for (int i = 0; i < 5; ++i) hw.row(i) = h.row(i) / kSigma[static_cast<std::size_t>(i)];
  CHECK((ps.basis() * hw).norm() < 1e-9 * hw.norm());
  CHECK((ps.basis() * ps.basis().transpose() - Eigen::MatrixXd::Identity(2, 2)).norm() < 1e-12);
  // a true rate leaves no parity, whatever it is
  const Eigen::Vector3d w(0.3, -1.2, 2.5);
  const Eigen::VectorXd m = h * w;
  CHECK(ps.parity(m.data()).norm() < 1e-6);
}

TEST_CASE("four sensors detect but cannot isolate; the fifth makes every pair distinguishable", "[parity]") {
  const ParitySpace four(tetrahedral(), {1.0, 1.0, 1.0, 1.0});
  CHECK(four.dof() == 1);
  CHECK(four.ambiguous_pairs().size() == 6);  // the thesis's starting point (sec. 1)
  const ParitySpace five(aux_geometry(), kSigma);
  CHECK(five.ambiguous_pairs().empty());
}

// GIVEN a noise-free epoch with a fault of size b in channel j, THEN the GLR picks j and
// estimates b exactly, for every channel including the noisy aux.
TEST_CASE("GLR isolation on hand-built parity vectors", "[parity]") {
  const MatrixX3 h = aux_geometry();
  const ParitySpace ps(h, kSigma);
  const double b = GENERATE(3e-5, -1e-3, 0.05);
  for (int j = 0; j < 5; ++j) {
    INFO("fault " << b << " in channel " << j);
    Eigen::VectorXd m = h * Eigen::Vector3d(0.1, 0.2, -0.3);
    m(j) += b;
    Eigen::VectorXd stat, mag;
    ps.glr(ps.parity(m.data()), stat, mag);
    Eigen::Index best = 0;
    stat.maxCoeff(&best);
    CHECK(best == j);
    CHECK(mag(j) == Approx(b).epsilon(1e-6));
    // the statistic of the true hypothesis is the whole parity energy
    CHECK(stat(j) == Approx(ps.parity(m.data()).squaredNorm()).epsilon(1e-9));
  }
}

TEST_CASE("chi-square thresholds match the closed form and the configured false-alarm rate", "[parity]") {
  // dof 2: P(chi2 > T) = exp(-T / 2)
  CHECK(chi_square_threshold(2, 0.01) == Approx(-2.0 * std::log(0.01)).epsilon(1e-10));
  CHECK(chi_square_threshold(1, 0.05) == Approx(1.959963985 * 1.959963985).epsilon(1e-8));
  CHECK(per_test_probability(1.0, 100.0) == Approx(1.0 / 360000.0));
  CHECK_THROWS(chi_square_threshold(2, 0.0));
  // GIVEN healthy white noise with heterogeneous sigmas (100x on the aux), THEN the per-epoch
  // chi-square test fires at the configured rate: the 95 % interval of the observed rate
  // contains it. Without whitening the aux's noise alone would fire almost every epoch.
  const MatrixX3 h = aux_geometry();
  const ParitySpace ps(h, kSigma);
  const double pfa = 0.01;
  ParityDetector det(ps.dof(), 1, chi_square_threshold(ps.dof(), pfa));
  Rng rng(42);
  const long n = 40000;
  long alarms = 0;
  double m[5];
  for (long k = 0; k < n; ++k) {
    const Eigen::Vector3d w(0.5 * std::sin(0.001 * static_cast<double>(k)), 0.2, -0.1);
    for (int i = 0; i < 5; ++i) m[i] = h.row(i).dot(w) + kSigma[static_cast<std::size_t>(i)] * rng.normal();
    alarms += det.update(ps.parity(m));
  }
  const Interval ci = clopper_pearson(alarms, n);
  INFO(alarms << " alarms in " << n << ": [" << ci.low << ", " << ci.high << "]");
  CHECK(ci.low <= pfa);
  CHECK(ci.high >= pfa);
}

TEST_CASE("the time-averaged statistic is chi-square with dof degrees of freedom when healthy", "[parity]") {
  const MatrixX3 h = aux_geometry();
  const ParitySpace ps(h, kSigma);
  ParityDetector det(ps.dof(), 200, 1e9);
  Rng rng(7);
  double m[5];
  RunningStats st;
  for (long k = 0; k < 200000; ++k) {
    for (int i = 0; i < 5; ++i) m[i] = h.row(i).dot(Eigen::Vector3d(1, 2, 3)) + kSigma[static_cast<std::size_t>(i)] * rng.normal();
    det.update(ps.parity(m));
    if (det.full() && k % 200 == 0) st.add(det.statistic());  // independent windows
  }
  CHECK(st.mean() == Approx(2.0).epsilon(0.1));      // E[chi2_2] = 2
  CHECK(st.stddev() * st.stddev() == Approx(4.0).epsilon(0.25));  // Var[chi2_2] = 4
  // a 3e-6 deg/s step in a main (about one sample's noise, 2.5 % of the thesis's tau) is
  // found by the average within a few windows
  ParityDetector avg(ps.dof(), 200, chi_square_threshold(ps.dof(), 1e-6));
  bool fired = false;
  for (long k = 0; k < 2000 && !fired; ++k) {
    for (int i = 0; i < 5; ++i) m[i] = h.row(i).dot(Eigen::Vector3d(1, 2, 3)) + kSigma[static_cast<std::size_t>(i)] * rng.normal();
    m[2] += 3e-6;
    fired = avg.update(ps.parity(m));
  }
  CHECK(fired);
}

// Fault estimates on hand-built parity sequences: q_k = s_j b_k + N(0, I) with the fault
// history b_k of each class, for a main of the 4 + aux group. The estimate must name the class
// and recover the size (or slope, or added sigma) within a few standard errors.
TEST_CASE("fault estimates tell step, ramp, noise increase, spike and stuck apart", "[parity][estimate]") {
  const ParitySpace ps(aux_geometry(), kSigma);
  const Eigen::VectorXd s = ps.signatures().col(1);  // sensor 2
  const double sb = 1.0 / s.norm();                  // per-sample sigma of the fault size
  const double dt = 0.01;
  const int n = 300;
  Rng rng(11);
  auto run = [&](auto b_of_k, bool transient = false, bool stuck = false) {
    FaultEvidence ev;
    ev.reset(ps.dof(), 1234, dt);
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd q(ps.dof());
      for (int i = 0; i < q.size(); ++i) q(i) = rng.normal();
      ev.add(q + s * b_of_k(k));
    }
    CHECK(ev.samples() == n);
    return ev.classify(s, transient, stuck);
  };
  const double b = 20.0 * sb;
  const FaultEstimate step = run([&](int) { return b; });
  CHECK(step.kind == FaultClass::step);
  CHECK(step.onset_k == 1234);
  CHECK(step.magnitude == Approx(b).margin(5.0 * sb / std::sqrt(n)));
  const double slope = 2.0 * sb;  // per second: 6 sb after 3 s
  const FaultEstimate ramp = run([&](int k) { return slope * k * dt; });
  CHECK(ramp.kind == FaultClass::ramp);
  CHECK(ramp.slope_per_s == Approx(slope).epsilon(0.1));
  CHECK(ramp.magnitude == Approx(slope * (n - 1) * dt).epsilon(0.1));
  const double extra = 5.0 * sb;  // added white noise, 5x the spec's
  const FaultEstimate noise = run([&](int) { return extra * rng.normal(); });
  CHECK(noise.kind == FaultClass::noise_increase);
  CHECK(noise.magnitude == Approx(extra).epsilon(0.15));
  const FaultEstimate spike = run([&](int k) { return k == 40 ? 200.0 * sb : 0.0; });
  CHECK(spike.kind == FaultClass::spike);
  CHECK(spike.magnitude == Approx(200.0 * sb).margin(5.0 * sb));
  CHECK(run([&](int) { return b; }, false, true).kind == FaultClass::stuck);
  // a short burst whose test no longer fires is a passed transient, reported as a spike
  CHECK(run([&](int k) { return k < 20 ? 3.0 * sb : 0.0; }, true).kind == FaultClass::spike);
  CHECK(std::string(to_string(FaultClass::noise_increase)) == "noise_increase");
}

// The online bias estimator: GIVEN healthy parity vectors around an offset c (every channel's
// bias seen through the parity basis), THEN the estimate converges to c within its own error
// (variance 1/n while it is a growing average, g/(2-g) once it is exponential), and the aux
// sensor's bias read back from it is the one put in.
TEST_CASE("the parity offset (bias) estimator converges, and recovers the aux sensor's bias", "[parity][bias]") {
  const ParitySpace ps(aux_geometry(), kSigma);
  const double aux_bias = 6.05e-4;  // deg/s: a 2.2-sigma EG-120 turn-on bias
  Rng rng(5);
  ParityOffset off;
  const double memory = 3000.0;  // epochs (30 s at 100 Hz)
  off.reset(ps.dof(), memory);
  const Eigen::Vector3d w(0.3, -0.2, 0.1);  // any constant rate: the parity space ignores it
  const MatrixX3 h = aux_geometry();
  double m[5];
  // the bias of channel j that alone explains an offset: the GLR's fault size for it
  auto bias_of = [&](const Eigen::VectorXd& offset, int j) {
    Eigen::VectorXd stat, size;
    ps.glr(offset, stat, size);
    return size(j);
  };
  for (long n = 1; n <= 20000; ++n) {
    for (int i = 0; i < 5; ++i) m[i] = h.row(i).dot(w) + kSigma[static_cast<std::size_t>(i)] * rng.normal() + (i == 4 ? aux_bias : 0.0);
    off.update(ps.parity(m));
    if (n == 500 || n == 2000) {
      INFO("after " << n << " epochs");
      CHECK(off.error_variance() == Approx(1.0 / static_cast<double>(n)));  // a growing average so far
      const double b = bias_of(off.offset(), 4);
      const double sd = std::sqrt(off.error_variance()) / ps.signatures().col(4).norm();
      CHECK(std::abs(b - aux_bias) < 5.0 * sd);
      CHECK(sd < aux_bias / 10.0);  // the estimate is a tenth of the bias or better
    }
  }
  CHECK(off.samples() == 20000);
  CHECK(off.error_variance() == Approx(1.0 / (2.0 * memory - 1.0)).epsilon(0.01));  // exponential
  const double b = bias_of(off.offset(), 4);
  CHECK(std::abs(b - aux_bias) < 5.0 * std::sqrt(off.error_variance()) / ps.signatures().col(4).norm());
  // a main's bias is not mistaken for the aux's: the same with the bias on sensor 2
  ParityOffset off2;
  off2.reset(ps.dof(), memory);
  for (long n = 1; n <= 2000; ++n) {
    for (int i = 0; i < 5; ++i) m[i] = kSigma[static_cast<std::size_t>(i)] * rng.normal() + (i == 1 ? 3e-5 : 0.0);
    off2.update(ps.parity(m));
  }
  CHECK(bias_of(off2.offset(), 1) == Approx(3e-5).epsilon(0.1));
  CHECK_THROWS_AS(off2.reset(2, 0.5), ModelError);
}
