#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "fdi/model/error.hpp"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/statistics.hpp"

using namespace fdi;

namespace {
constexpr double kDt = 0.01;
// Healthy signal: a slow sine, so that "stuck" and "added" faults are told apart.
double healthy(long k) { return 2.0 + std::sin(0.05 * static_cast<double>(k)); }

std::vector<double> run(const FaultSpec& spec, long epochs = 400) {
  FaultInjector f(spec, kDt, 99);
  std::vector<double> out;
  for (long k = 0; k < epochs; ++k) out.push_back(f.apply(k, healthy(k)));
  return out;
}

FaultSpec base(FaultType t) {
  FaultSpec s;
  s.type = t;
  s.channel = 0;
  s.onset_s = 1.0;  // epoch 100
  return s;
}
}  // namespace

TEST_CASE("onset index: the first sample with t_k >= onset", "[faults]") {
  CHECK(onset_index(20.0, 0.01) == 2000);
  CHECK(onset_index(0.0, 0.01) == 0);
  CHECK(onset_index(20.005, 0.01) == 2001);
}

TEST_CASE("every fault mode has its shape (sec. 2.2.3)", "[faults]") {
  SECTION("step: constant offset from the onset on") {
    auto s = base(FaultType::step);
    s.magnitude_deg_s = 0.5;
    const auto y = run(s);
    CHECK(y[99] == healthy(99));
    for (long k : {100L, 150L, 399L}) CHECK(y[k] - healthy(k) == Approx(0.5));
  }
  SECTION("ramp: slope * (t - onset), zero at the onset sample") {
    auto s = base(FaultType::ramp);
    s.slope_deg_s2 = 0.05;
    const auto y = run(s);
    CHECK(y[100] == Approx(healthy(100)));
    CHECK(y[101] - healthy(101) == Approx(0.05 * 0.01));
    CHECK(y[300] - healthy(300) == Approx(0.05 * 2.0));
  }
  SECTION("stuck: holds the last healthy value") {
    const auto y = run(base(FaultType::stuck));
    for (long k : {100L, 200L, 399L}) CHECK(y[k] == healthy(99));
  }
  SECTION("cyclic: added sinusoid of the given amplitude and frequency") {
    auto s = base(FaultType::cyclic);
    s.amplitude_deg_s = 0.3;
    s.frequency_hz = 2.5;  // period 0.4 s = 40 samples
    const auto y = run(s);
    CHECK(y[100] - healthy(100) == Approx(0.0).margin(1e-12));
    CHECK(y[110] - healthy(110) == Approx(0.3));   // quarter period
    CHECK(y[130] - healthy(130) == Approx(-0.3));  // three quarters
  }
  SECTION("erratic: coloured noise of the given std, correlated between samples") {
    auto s = base(FaultType::erratic);
    s.sigma_deg_s = 0.2;
    s.correlation_time_s = 0.1;
    FaultInjector f(s, kDt, 5);
    RunningStats st;
    double prev = 0.0, lag1 = 0.0;
    long n = 0;
    for (long k = 100; k < 200100; ++k) {
      const double e = f.apply(k, 0.0);
      st.add(e);
      if (k > 100) {
        lag1 += e * prev;
        ++n;
      }
      prev = e;
    }
    CHECK(st.stddev() == Approx(0.2).epsilon(0.05));
    const double rho = lag1 / static_cast<double>(n) / (st.stddev() * st.stddev());
    CHECK(rho == Approx(std::exp(-0.01 / 0.1)).margin(0.03));  // not white
  }
  SECTION("spike: spike_count impulses spike_interval_s apart, nothing else") {
    auto s = base(FaultType::spike);
    s.magnitude_deg_s = 2.0;
    s.spike_count = 3;
    s.spike_interval_s = 0.5;
    const auto y = run(s, 400);
    int spikes = 0;
    for (long k = 0; k < 400; ++k) {
      const bool expect = k == 100 || k == 150 || k == 200;
      CHECK((y[k] - healthy(k)) == Approx(expect ? 2.0 : 0.0).margin(1e-12));
      spikes += expect;
    }
    CHECK(spikes == 3);
  }
  SECTION("stuck with changing variance: held value plus noise whose std grows") {
    auto s = base(FaultType::stuck_variance);
    s.sigma_deg_s = 0.01;
    s.sigma_growth_deg_s2 = 0.1;
    FaultInjector f(s, kDt, 3);
    f.apply(99, 7.0);
    RunningStats early, late;
    for (long k = 100; k < 100000; ++k) {
      const double v = f.apply(k, healthy(k)) - 7.0;
      if (k < 110) early.add(v);
      if (k >= 99000) late.add(v);
    }
    CHECK(std::abs(early.mean()) < 0.05);
    CHECK(late.stddev() == Approx(0.01 + 0.1 * 994.95).epsilon(0.15));
  }
  SECTION("saturation: clipped at the limit, or a reduced gain beyond it") {
    auto s = base(FaultType::saturation);
    s.limit_deg_s = 2.5;
    FaultInjector hard(s, kDt, 1);
    CHECK(hard.apply(200, 3.0) == 2.5);
    CHECK(hard.apply(201, -4.0) == -2.5);
    CHECK(hard.apply(202, 1.0) == 1.0);
    s.gain_beyond = 0.5;
    FaultInjector soft(s, kDt, 1);
    CHECK(soft.apply(200, 3.5) == Approx(3.0));
  }
  SECTION("a fault with a duration ends") {
    auto s = base(FaultType::step);
    s.magnitude_deg_s = 1.0;
    s.duration_s = 0.5;
    const auto y = run(s);
    CHECK(y[149] - healthy(149) == Approx(1.0));
    CHECK(y[150] == healthy(150));
  }
}

TEST_CASE("fault parameters are validated", "[faults]") {
  auto s = base(FaultType::cyclic);
  CHECK_THROWS_AS(validate_fault_spec(s), ModelError);  // frequency 0
  s = base(FaultType::spike);
  s.spike_count = 0;
  CHECK_THROWS_AS(validate_fault_spec(s), ModelError);
  s = base(FaultType::step);
  s.onset_s = -1;
  CHECK_THROWS_AS(validate_fault_spec(s), ModelError);
  CHECK(fault_type_from_string("stuck_variance") == FaultType::stuck_variance);
  CHECK_FALSE(fault_type_from_string("wobble").has_value());
  CHECK(std::string(to_string(FaultType::ramp)) == "ramp");
}
