// The re-timed replay (core/simulation/retimed_recording.hpp): a recording with every unit on its
// own clock, resampled onto the group's grid; and its `retime:` block in a real-data experiment.
#include <catch2/catch.hpp>

#include "recording_fixture.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "experiment_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/model/error.hpp"
#include "fdi/simulation/retimed_recording.hpp"

using namespace fdi;

namespace {

constexpr double kRateHz = 120.0;

// Unit u, axis a: a + b t per epoch (exactly linear in time, so every interpolation is exact).
double ramp(int u, int a, double t_s) { return 2.0 * u - 1.5 * a + (3.0 + u + a) * t_s; }

Recording linear_recording(int units = 4, double duration_s = 10.0) {
  Recording r = test::blank_recording("linear", units, duration_s, kRateHz);
  const double period_s = 8'333'333e-9;  // the grid's (grid_period_ns(120))
  for (long k = 0; k < r.epochs; ++k)
    for (int u = 0; u < units; ++u)
      for (int a = 0; a < 3; ++a) r.at(k, u)[a] = ramp(u, a, static_cast<double>(k) * period_s);
  return r;
}

RetimeSpec quiet_spec() {
  RetimeSpec s;  // clocks drawn, but nothing that moves a stamp or loses a sample
  s.jitter_ms = 0.0;
  s.drop_probability = 0.0;
  s.late_probability = 0.0;
  s.bad_sample_probability = 0.0;
  return s;
}

bool same(const Recording& a, const Recording& b) { return a.rate_deg_s == b.rate_deg_s && a.present == b.present; }

}  // namespace

TEST_CASE("retimed recording: each unit draws its own clock, deterministic per seed", "[retimed_recording]") {
  const RetimeSpec s;
  const auto c1 = draw_unit_clocks(s, 4, 42);
  const auto c2 = draw_unit_clocks(s, 4, 42);
  const auto c3 = draw_unit_clocks(s, 4, 43);
  for (int u = 0; u < 4; ++u) {
    const UnitClock& c = c1[static_cast<std::size_t>(u)];
    CHECK(c.rate_hz == c2[static_cast<std::size_t>(u)].rate_hz);
    CHECK(c.rate_hz != c3[static_cast<std::size_t>(u)].rate_hz);
    CHECK(c.rate_hz >= 100.0);
    CHECK(c.rate_hz <= 2000.0);
    CHECK(std::abs(c.drift_ppm) <= 200.0);
    CHECK(c.phase_s >= 0.0);
    CHECK(c.phase_s < 1.0 / c.rate_hz * 1.001);
    CHECK(c.burst >= 1);
    CHECK(c.burst <= 16);
  }
  CHECK(c1[0].rate_hz != c1[1].rate_hz);  // units differ
  // log-uniform: over many draws about half below the geometric mean (447 Hz)
  int below = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) below += draw_unit_clocks(s, 1, seed)[0].rate_hz < std::sqrt(100.0 * 2000.0);
  CHECK(below > 200);
  CHECK(below < 300);
  // a set
  RetimeSpec set;
  set.rates_hz = {200.0, 1600.0};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const double r = draw_unit_clocks(set, 1, seed)[0].rate_hz;
    CHECK((r == 200.0 || r == 1600.0));
  }

  const Recording rec = linear_recording(4, 5.0);
  CHECK(same(retime_recording(rec, kRateHz, s, 9), retime_recording(rec, kRateHz, s, 9)));
  CHECK_FALSE(same(retime_recording(rec, kRateHz, s, 9), retime_recording(rec, kRateHz, s, 10)));
}

TEST_CASE("retimed recording: a linear recording comes back exactly at every rate, phase and drift", "[retimed_recording]") {
  // GIVEN a recording linear in time, units on their own clocks (no jitter, nothing lost)
  const Recording rec = linear_recording();
  const std::uint64_t seed = GENERATE(1, 2, 3, 4, 5);
  RetimeReport rep;
  const Recording out = retime_recording(rec, kRateHz, quiet_spec(), seed, &rep);
  // THEN every epoch between a unit's first and last sample is there, equal to the recording (up to
  // the stamps' rounding to whole ns: < 1e-8 deg/s on these slopes)
  REQUIRE(out.epochs == rec.epochs);
  for (int u = 0; u < 4; ++u) {
    const UnitRetimeReport& r = rep.units[static_cast<std::size_t>(u)];
    INFO("unit " << u << " at " << r.clock.rate_hz << " Hz, drift " << r.clock.drift_ppm << " ppm, burst " << r.clock.burst);
    CHECK(r.retimer.rejected() == 0);
    CHECK(r.retimer.gap_epochs == 0);
    CHECK(r.absent_epochs <= 2);  // before the unit's first sample, after its last
    CHECK(r.absent_epochs == rec.epochs - r.retimer.epochs);
    for (long k = 1; k + 1 < rec.epochs; ++k) {
      REQUIRE(out.has(k, u));
      for (int a = 0; a < 3; ++a) REQUIRE(out.at(k, u)[a] == Approx(rec.at(k, u)[a]).margin(1e-7));
    }
  }
}

TEST_CASE("retimed recording: jitter moves a value by at most its slope times the jitter", "[retimed_recording]") {
  const Recording rec = linear_recording();
  RetimeSpec s = quiet_spec();
  s.jitter_ms = 1.0;
  RetimeReport rep;
  const Recording out = retime_recording(rec, kRateHz, s, 77, &rep);
  for (int u = 0; u < 4; ++u)
    for (long k = 2; k + 2 < rec.epochs; ++k) {
      if (!out.has(k, u)) continue;
      for (int a = 0; a < 3; ++a) REQUIRE(std::abs(out.at(k, u)[a] - rec.at(k, u)[a]) <= (3.0 + u + a) * 1e-3 + 1e-9);
    }
}

TEST_CASE("retimed recording: bad samples, late and lost ones are counted and never change a value", "[retimed_recording]") {
  // GIVEN no jitter (so every real sample is in order unless delivered late)
  const Recording rec = linear_recording();
  RetimeSpec s = quiet_spec();
  s.bad_sample_probability = 0.05;
  RetimeReport rep;
  const Recording bad = retime_recording(rec, kRateHz, s, 5, &rep);
  // THEN every bad sample was rejected and the recording is the one without them
  CHECK(same(bad, retime_recording(rec, kRateHz, quiet_spec(), 5)));
  long injected = 0;
  for (const auto& u : rep.units) {
    CHECK(u.bad_injected > 0);
    CHECK(u.retimer.rejected() == u.bad_injected);
    CHECK(u.retimer.repeated > 0);
    CHECK(u.retimer.backward > 0);
    CHECK(u.retimer.future > 0);
    CHECK(u.retimer.nan > 0);
    CHECK(u.retimer.inf > 0);
    injected += u.bad_injected;
  }
  CHECK(injected > 100);

  // late samples (behind later ones: rejected) and drops leave holes the retimer bridges
  s = quiet_spec();
  s.late_probability = 0.02;
  s.drop_probability = 0.02;
  const Recording holes = retime_recording(rec, kRateHz, s, 5, &rep);
  for (int u = 0; u < 4; ++u) {
    const UnitRetimeReport& r = rep.units[static_cast<std::size_t>(u)];
    CHECK(r.late > 0);
    CHECK(r.dropped > 0);
    CHECK(r.retimer.backward <= r.late);
    for (long k = 1; k + 1 < rec.epochs; ++k) {
      if (!holes.has(k, u)) continue;
      for (int a = 0; a < 3; ++a) REQUIRE(holes.at(k, u)[a] == Approx(rec.at(k, u)[a]).margin(1e-7));
    }
  }
}

TEST_CASE("retimed recording: a hole in the recording longer than the max gap leaves the unit absent there",
          "[retimed_recording]") {
  Recording rec = linear_recording(2, 4.0);
  for (long k = 200; k < 230; ++k) rec.present[static_cast<std::size_t>(k) * 2 + 1] = 0;  // unit 2: 250 ms
  rec.present[static_cast<std::size_t>(300) * 2] = 0;  // unit 1: one row (8 ms): bridged
  RetimeReport rep;
  const Recording out = retime_recording(rec, kRateHz, quiet_spec(), 3, &rep);
  for (long k = 201; k < 229; ++k) CHECK_FALSE(out.has(k, 1));
  CHECK(out.has(150, 1));
  CHECK(out.has(250, 1));
  CHECK(out.has(300, 0));
  CHECK(out.at(300, 0)[1] == Approx(rec.at(299, 0)[1] + (rec.at(301, 0)[1] - rec.at(299, 0)[1]) / 2).margin(1e-9));
  CHECK(rep.units[1].retimer.gap_epochs >= 28);
  CHECK(rep.units[1].not_recorded > 0);
  CHECK(rep.units[0].retimer.gap_epochs == 0);
}

TEST_CASE("retimed recording: a bad spec is an error naming the field", "[retimed_recording]") {
  RetimeSpec s;
  s.burst_min = 0;
  CHECK_THROWS_WITH(validate_retime_spec(s), Catch::Contains("burst"));
  s = RetimeSpec{};
  s.rate_min_hz = 3000.0;
  CHECK_THROWS_WITH(validate_retime_spec(s), Catch::Contains("rate"));
  s = RetimeSpec{};
  s.max_gap_ms = 0.0;
  CHECK_THROWS_AS(retime_recording(linear_recording(1, 1.0), kRateHz, s, 1), ModelError);
}

namespace {

std::string retime_yaml(const std::string& retime) {
  const std::string src = FDI_SOURCE_DIR;
  return "experiment:\n"                                                                          // 1
         "  name: retimed\n"                                                                      // 2
         "  protocol: false_alarm\n"                                                              // 3
         "  group: " + src + "/configs/groups/quadrotor_mimu.yaml\n"                              // 4
         "  recording_format: " + src + "/configs/recordings/quadrotor_mimu_paths.yaml\n"         // 5
         "  recordings: [" + src + "/data/quadrotor-mimu/horizontal/path_1]\n"                    // 6
         "  retime:\n" + retime;                                                                  // 7, 8..
}

config::ConfigError retime_error(const std::string& retime) {
  try {
    config::parse_experiment(retime_yaml(retime), "rt.yaml");
  } catch (const config::ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError");
  return config::ConfigError("", 0, "", "");
}

}  // namespace

TEST_CASE("real-data experiments: the retime block, its defaults and its errors", "[retimed_recording]") {
  const auto e = config::parse_experiment(retime_yaml("    rates_hz: [200, 1000]\n    jitter_ms: 0.5\n    burst_samples: 4\n"),
                                          "rt.yaml");
  REQUIRE(e.retime);
  CHECK(e.retime->rates_hz == std::vector<double>{200, 1000});
  CHECK(e.retime->jitter_ms == 0.5);
  CHECK(e.retime->burst_min == 4);
  CHECK(e.retime->burst_max == 4);
  CHECK(e.retime->drift_ppm == 200.0);  // default
  const auto r = config::parse_experiment(retime_yaml("    rate_hz: [150, 900]\n    burst_samples: [2, 8]\n"), "rt.yaml");
  CHECK(r.retime->rate_min_hz == 150.0);
  CHECK(r.retime->rate_max_hz == 900.0);
  CHECK(r.retime->burst_min == 2);
  CHECK(r.retime->burst_max == 8);
  const auto d = config::parse_experiment(retime_yaml("    {}\n"), "rt.yaml");
  CHECK(d.retime);
  CHECK_FALSE(config::parse_experiment(retime_yaml("    {}\n").substr(0, retime_yaml("").find("  retime:")), "rt.yaml").retime);

  auto err = retime_error("    drift_ppm: 100\n    jiter_ms: 1\n");
  CHECK(err.file() == "rt.yaml");
  CHECK(err.line() == 9);
  CHECK(err.key() == "experiment.retime.jiter_ms");
  err = retime_error("    rate_hz: [2000, 100]\n");
  CHECK(err.line() == 8);
  CHECK(err.key() == "experiment.retime.rate_hz");
  err = retime_error("    rate_hz: [100, 2000]\n    rates_hz: [200]\n");
  CHECK(err.key() == "experiment.retime.rates_hz");
  err = retime_error("    drop_probability: 1.5\n");
  CHECK(err.key() == "experiment.retime.drop_probability");
  err = retime_error("    burst_samples: [0, 4]\n");
  CHECK(err.line() == 8);
}
