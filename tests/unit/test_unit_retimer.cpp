// fdi::UnitRetimer (core/runtime/unit_retimer.hpp): one unit's timestamped samples onto the
// group's epoch grid.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "fdi/model/error.hpp"
#include "fdi/runtime/unit_retimer.hpp"

using namespace fdi;

namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kUnixNs = 1'700'000'000'000'000'000;  // a stamp as a ROS 2 header carries it

RetimerConfig config(double grid_hz, std::int64_t max_gap_ns = 50 * kMs) {
  RetimerConfig c;
  c.period_ns = grid_period_ns(grid_hz);
  c.max_gap_ns = max_gap_ns;
  c.future_tolerance_ns = 100 * kMs;
  return c;
}

// A linear signal per axis, of the time since `base` (s): linear interpolation reproduces it.
struct Linear {
  std::int64_t base_ns;
  double at(int axis, std::int64_t t_ns) const {
    const double t = static_cast<double>(t_ns - base_ns) * 1e-9;
    return (1.0 + axis) * 3.0 - (axis + 2) * 17.5 * t;
  }
};

struct Produced {
  std::int64_t epoch;
  double v[3];
};

// Pushes one sample; appends what it produced.
SampleVerdict push(UnitRetimer& r, std::int64_t stamp, const double* v, std::int64_t arrival, std::vector<Produced>& out) {
  const SampleVerdict verdict = r.push(stamp, v, arrival);
  for (int i = 0; i < r.produced(); ++i) out.push_back({r.epoch(i), {r.values(i)[0], r.values(i)[1], r.values(i)[2]}});
  return verdict;
}

SampleVerdict push_linear(UnitRetimer& r, const Linear& s, std::int64_t stamp, std::int64_t arrival,
                          std::vector<Produced>& out) {
  const double v[3] = {s.at(0, stamp), s.at(1, stamp), s.at(2, stamp)};
  return push(r, stamp, v, arrival, out);
}

}  // namespace

TEST_CASE("unit retimer: the grid period is the group's, in whole ns", "[unit_retimer]") {
  CHECK(grid_period_ns(120.0) == 8'333'333);
  CHECK(grid_period_ns(200.0) == 5'000'000);
  CHECK(grid_period_ns(1e12) == 1);
  CHECK_THROWS_AS(grid_period_ns(0.0), ModelError);
  CHECK_THROWS_AS(grid_period_ns(std::nan("")), ModelError);
  CHECK_THROWS_AS(UnitRetimer(0, config(120.0)), ModelError);
  RetimerConfig c = config(120.0);
  c.period_ns = 0;
  CHECK_THROWS_AS(UnitRetimer(3, c), ModelError);
  c = config(120.0);
  c.max_gap_ns = 0;
  CHECK_THROWS_AS(UnitRetimer(3, c), ModelError);
  c = config(120.0);
  c.future_tolerance_ns = -1;
  CHECK_THROWS_AS(UnitRetimer(3, c), ModelError);
}

TEST_CASE("unit retimer: a linear signal is reproduced exactly on every epoch, at any rate and phase", "[unit_retimer]") {
  // GIVEN a unit at its own rate and phase, sampling a linear signal, into a grid
  const double unit_hz = GENERATE(100.0, 119.9, 120.0, 333.3, 1000.0, 2000.0);
  const double grid_hz = GENERATE(120.0, 200.0);
  const double phase = GENERATE(0.0, 0.37, 0.999);  // of one unit period
  const std::int64_t base = GENERATE(std::int64_t{0}, kUnixNs, -kUnixNs / 7);
  UnitRetimer r(3, config(grid_hz));
  const Linear sig{base};
  const double period_s = 1.0 / unit_hz;
  std::vector<Produced> out;
  const std::int64_t first = base + static_cast<std::int64_t>(std::llround(phase * period_s * 1e9));
  std::int64_t stamp = first;
  // WHEN 2 s of its samples come in, each stamped where it was taken
  const int n = static_cast<int>(2.0 * unit_hz);
  for (int i = 0; i < n; ++i) {
    stamp = first + static_cast<std::int64_t>(std::llround(i * period_s * 1e9));
    REQUIRE(push_linear(r, sig, stamp, stamp + 2 * kMs, out) == SampleVerdict::accepted);
  }
  // THEN every epoch in (first, last] comes out once, in order, and equals the signal there
  const std::int64_t P = r.config().period_ns;
  std::int64_t k0 = r.epoch_at_or_before(first);
  if (k0 * P != first) ++k0;  // the first epoch at or after the first sample
  const std::int64_t k1 = r.epoch_at_or_before(stamp);
  REQUIRE(static_cast<std::int64_t>(out.size()) == k1 - k0 + 1);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::int64_t k = k0 + static_cast<std::int64_t>(i);
    REQUIRE(out[i].epoch == k);
    for (int a = 0; a < 3; ++a) REQUIRE(out[i].v[a] == Approx(sig.at(a, k * P)).margin(1e-9));
  }
  CHECK(r.counters().accepted == n);
  CHECK(r.counters().epochs == static_cast<long>(out.size()));
  CHECK(r.counters().rejected() == 0);
  CHECK(r.counters().gap_epochs == 0);
}

TEST_CASE("unit retimer: the grid is anchored at t = 0, so two units agree on the epochs without coordination",
          "[unit_retimer]") {
  // GIVEN two units of one signal with different rates and phases
  UnitRetimer a(3, config(120.0));
  UnitRetimer b(3, config(120.0));
  const Linear sig{kUnixNs};
  std::vector<Produced> oa, ob;
  for (int i = 0; i < 1000; ++i) push_linear(a, sig, kUnixNs + 1'234'567 + i * 1'000'000, kUnixNs + i * 1'000'000 + 5 * kMs, oa);
  for (int i = 0; i < 200; ++i) push_linear(b, sig, kUnixNs + 4'444'444 + i * 5'000'000, kUnixNs + i * 5'000'000 + 9 * kMs, ob);
  // THEN the epochs both produced carry the same index for the same instant, and the same value
  REQUIRE(!oa.empty());
  REQUIRE(!ob.empty());
  long common = 0;
  for (const auto& pa : oa)
    for (const auto& pb : ob)
      if (pa.epoch == pb.epoch) {
        ++common;
        for (int c = 0; c < 3; ++c) CHECK(pa.v[c] == Approx(pb.v[c]).margin(1e-9));
      }
  CHECK(common > 100);
  // epoch k is the instant k * period_ns of the common base
  CHECK(oa.front().epoch == (kUnixNs + 1'234'567) / 8'333'333 + 1);
}

TEST_CASE("unit retimer: a faster unit gives one epoch per grid period, a slower one several per sample",
          "[unit_retimer]") {
  SECTION("1 kHz into a 100 Hz grid: an epoch every 10th sample, none in between") {
    UnitRetimer r(3, config(100.0));
    const Linear sig{0};
    std::vector<Produced> out;
    std::vector<int> per_push;
    for (int i = 0; i < 1000; ++i) {
      push_linear(r, sig, 300'000 + i * 1'000'000, i * 1'000'000 + 3 * kMs, out);
      per_push.push_back(r.produced());
    }
    // samples at 0.3, 1.3, ... ms: epoch k (10 k ms) completes on the sample at 10 k + 0.3 ms
    for (int i = 0; i < 1000; ++i) REQUIRE(per_push[static_cast<std::size_t>(i)] == ((i >= 1 && i % 10 == 0) ? 1 : 0));
    REQUIRE(out.size() == 99);
    CHECK(out.front().epoch == 1);
    CHECK(out.back().epoch == 99);
    CHECK(out[4].v[0] == Approx(sig.at(0, 5 * 10 * kMs)).margin(1e-9));
  }
  SECTION("100 Hz into a 200 Hz grid: two epochs on each sample, between the same two samples") {
    UnitRetimer r(3, config(200.0));
    const Linear sig{0};
    std::vector<Produced> out;
    std::vector<int> per_push;
    for (int i = 0; i < 100; ++i) {
      push_linear(r, sig, 7 * kMs + i * 10 * kMs, 7 * kMs + i * 10 * kMs + kMs, out);
      per_push.push_back(r.produced());
    }
    CHECK(per_push[0] == 0);
    for (std::size_t i = 1; i < per_push.size(); ++i) REQUIRE(per_push[i] == 2);
    REQUIRE(out.size() == 198);
    for (std::size_t i = 0; i < out.size(); ++i) {
      REQUIRE(out[i].epoch == 2 + static_cast<std::int64_t>(i));
      REQUIRE(out[i].v[2] == Approx(sig.at(2, out[i].epoch * 5 * kMs)).margin(1e-9));
    }
  }
}

TEST_CASE("unit retimer: repeated, backward and far-future stamps are bad samples and change nothing",
          "[unit_retimer]") {
  // GIVEN two retimers fed the same good samples, one of them also bad ones between
  UnitRetimer clean(3, config(120.0));
  UnitRetimer dirty(3, config(120.0));
  const Linear sig{kUnixNs};
  std::vector<Produced> oc, od;
  const double junk[3] = {-1.0, 0.1, 7.0};  // what a repeated row of a recording carries
  long bad = 0;
  for (int i = 0; i < 600; ++i) {
    const std::int64_t s = kUnixNs + 2'100'000 + i * 2'500'000;  // 400 Hz
    const std::int64_t arrival = s + 3 * kMs;
    REQUIRE(push_linear(clean, sig, s, arrival, oc) == SampleVerdict::accepted);
    REQUIRE(push_linear(dirty, sig, s, arrival, od) == SampleVerdict::accepted);
    if (i % 7 != 3) continue;
    const std::int64_t last = dirty.last_stamp_ns();
    const std::int64_t next = dirty.next_epoch();
    const std::size_t before = od.size();
    // WHEN a bad sample comes
    SampleVerdict v{};
    switch ((i / 7) % 4) {
      case 0: v = push(dirty, s, junk, arrival, od); CHECK(v == SampleVerdict::duplicate); break;          // repeats
      case 1: v = push(dirty, s - 1, junk, arrival, od); CHECK(v == SampleVerdict::out_of_order); break;   // 1 ns back
      case 2: v = push(dirty, s - 40 * kMs, junk, arrival, od); CHECK(v == SampleVerdict::out_of_order); break;
      default:  // 10 s in the future
        v = push(dirty, arrival + 10'000 * kMs, junk, arrival, od);
        CHECK(v == SampleVerdict::out_of_order);
    }
    ++bad;
    // THEN it is rejected and leaves the state as it was
    CHECK(dirty.produced() == 0);
    CHECK(od.size() == before);
    CHECK(dirty.last_stamp_ns() == last);
    CHECK(dirty.next_epoch() == next);
  }
  // and the epochs are exactly those of the clean stream
  REQUIRE(od.size() == oc.size());
  for (std::size_t i = 0; i < oc.size(); ++i) {
    REQUIRE(od[i].epoch == oc[i].epoch);
    for (int a = 0; a < 3; ++a) REQUIRE(od[i].v[a] == oc[i].v[a]);
  }
  const RetimerCounters& c = dirty.counters();
  CHECK(c.rejected() == bad);
  CHECK(c.repeated + c.backward + c.future == bad);
  CHECK(c.repeated > 0);
  CHECK(c.backward > 0);
  CHECK(c.future > 0);
  CHECK(c.accepted == 600);
  CHECK(clean.counters().rejected() == 0);
}

TEST_CASE("unit retimer: the future tolerance is measured from the arrival, also for the first sample",
          "[unit_retimer]") {
  RetimerConfig cfg = config(120.0);
  cfg.future_tolerance_ns = 5 * kMs;
  UnitRetimer r(3, cfg);
  const double v[3] = {1, 2, 3};
  CHECK(r.push(kUnixNs + 5 * kMs + 1, v, kUnixNs) == SampleVerdict::out_of_order);
  CHECK_FALSE(r.started());
  CHECK(r.counters().future == 1);
  CHECK(r.push(kUnixNs + 5 * kMs, v, kUnixNs) == SampleVerdict::accepted);  // at the tolerance: fine
  // a stamp far in the past of its arrival is only late: taken
  CHECK(r.push(kUnixNs + 6 * kMs, v, kUnixNs + 900 * kMs) == SampleVerdict::accepted);
  // extreme stamps do not overflow the checks
  CHECK(r.push(std::numeric_limits<std::int64_t>::max(), v, std::numeric_limits<std::int64_t>::min()) ==
        SampleVerdict::out_of_order);
  CHECK(r.last_stamp_ns() == kUnixNs + 6 * kMs);
}

TEST_CASE("unit retimer: NaN and infinite values are bad samples and change nothing", "[unit_retimer]") {
  UnitRetimer r(3, config(120.0));
  const Linear sig{0};
  std::vector<Produced> out;
  REQUIRE(push_linear(r, sig, 1 * kMs, 2 * kMs, out) == SampleVerdict::accepted);
  const double nan3[3] = {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0};
  const double inf3[3] = {0.0, 0.0, -std::numeric_limits<double>::infinity()};
  // fresh stamps that would complete epoch 1 (8.33 ms): still nothing
  CHECK(push(r, 9 * kMs, nan3, 10 * kMs, out) == SampleVerdict::nan);
  CHECK(push(r, 9 * kMs, inf3, 10 * kMs, out) == SampleVerdict::inf);
  CHECK(out.empty());
  CHECK(r.last_stamp_ns() == 1 * kMs);
  CHECK(r.counters().nan == 1);
  CHECK(r.counters().inf == 1);
  // the next good sample interpolates from the last good one
  REQUIRE(push_linear(r, sig, 10 * kMs, 11 * kMs, out) == SampleVerdict::accepted);
  REQUIRE(out.size() == 1);
  CHECK(out[0].epoch == 1);
  CHECK(out[0].v[1] == Approx(sig.at(1, 8'333'333)).margin(1e-9));
}

TEST_CASE("unit retimer: no interpolation across a gap longer than max_gap_ns: those epochs are absent",
          "[unit_retimer]") {
  // GIVEN a 1 kHz unit into a 100 Hz grid, max gap 30 ms
  UnitRetimer r(3, config(100.0, 30 * kMs));
  const Linear sig{0};
  std::vector<Produced> out;
  for (int i = 0; i <= 100; ++i) push_linear(r, sig, 500'000 + i * kMs, 500'000 + i * kMs + kMs, out);  // to 100.5 ms
  const std::size_t before = out.size();
  REQUIRE(before == 10);  // epochs 1..10
  SECTION("a gap of 30 ms is bridged") {
    push_linear(r, sig, 130'500'000, 131 * kMs, out);  // epochs 11, 12, 13 (110, 120, 130 ms)
    REQUIRE(out.size() == before + 3);
    CHECK(out.back().epoch == 13);
    CHECK(out.back().v[0] == Approx(sig.at(0, 130 * kMs)).margin(1e-9));
    CHECK(r.counters().gap_epochs == 0);
  }
  SECTION("a gap of 30 ms + 1 ns is not: its epochs are absent, counted, and the unit resumes after it") {
    push_linear(r, sig, 130'500'001, 131 * kMs, out);
    CHECK(out.size() == before);  // epochs 11, 12, 13 not produced
    CHECK(r.counters().gap_epochs == 3);
    for (int i = 1; i <= 20; ++i) push_linear(r, sig, 130'500'001 + i * kMs, 131 * kMs + i * kMs, out);
    REQUIRE(out.size() == before + 2);  // 140 and 150 ms
    CHECK(out[before].epoch == 14);
    CHECK(out[before].v[2] == Approx(sig.at(2, 140 * kMs)).margin(1e-9));
  }
  SECTION("a sample exactly on an epoch after a gap gives that epoch") {
    push_linear(r, sig, 200 * kMs, 201 * kMs, out);
    REQUIRE(out.size() == before + 1);
    CHECK(out.back().epoch == 20);
    CHECK(r.counters().gap_epochs == 9);  // 11..19
  }
}

TEST_CASE("unit retimer: bursts change nothing, only stamps matter", "[unit_retimer]") {
  // GIVEN one 1.6 kHz stream delivered one sample at a time and in FIFO bursts of 16
  UnitRetimer single(3, config(120.0));
  UnitRetimer burst(3, config(120.0));
  const Linear sig{kUnixNs};
  std::vector<Produced> os, ob;
  std::vector<int> produced_per_push;
  const std::int64_t P = 625'000;
  for (int i = 0; i < 3200; ++i) {
    const std::int64_t s = kUnixNs + 111'111 + i * P;
    push_linear(single, sig, s, s + kMs, os);
    const std::int64_t burst_arrival = kUnixNs + 111'111 + (i / 16 * 16 + 15) * P + kMs;  // when its FIFO is read
    push_linear(burst, sig, s, burst_arrival, ob);
  }
  REQUIRE(os.size() == ob.size());
  REQUIRE(os.size() > 230);
  for (std::size_t i = 0; i < os.size(); ++i) {
    REQUIRE(os[i].epoch == ob[i].epoch);
    for (int a = 0; a < 3; ++a) REQUIRE(os[i].v[a] == ob[i].v[a]);
  }
  CHECK(burst.counters().rejected() == 0);
}

TEST_CASE("unit retimer: after reset the next sample starts afresh and no epoch is produced twice", "[unit_retimer]") {
  UnitRetimer r(3, config(100.0));
  const Linear sig{0};
  std::vector<Produced> out;
  for (int i = 0; i < 50; ++i) push_linear(r, sig, 1 * kMs + i * 2 * kMs, 2 * kMs + i * 2 * kMs, out);  // to 99 ms
  REQUIRE(out.back().epoch == 9);
  r.reset();
  CHECK_FALSE(r.started());
  // the unit's clock restarted 60 ms back: its stamps are taken again, epochs 1..9 are not repeated
  for (int i = 0; i < 30; ++i) push_linear(r, sig, 40 * kMs + i * 2 * kMs, 200 * kMs + i * 2 * kMs, out);  // to 98 ms
  CHECK(out.back().epoch == 9);
  CHECK(out.size() == 9);
  push_linear(r, sig, 100 * kMs, 300 * kMs, out);
  REQUIRE(out.size() == 10);
  CHECK(out.back().epoch == 10);
  CHECK(out.back().v[0] == Approx(sig.at(0, 100 * kMs)).margin(1e-9));
}
