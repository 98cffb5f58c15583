#include <catch2/catch.hpp>
#include <string>

#include "fdi/config/group_config.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/runtime/pipeline.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/simulation/sensor_model.hpp"

using namespace fdi;

namespace {
GroupModel glr_group() { return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/parity_glr.yaml"); }

struct Run {
  long isolated_at = -1;
  int isolated = -1;
  long detected_at = -1;
  bool helper_fault = false;
  std::vector<int> all;
  IsolationOutput at_isolation;  // the strategy's output (and fault estimate) when it isolated
};

/// 40 s at 100 Hz, w = 0; a step of `magnitude` (or a ramp of `slope`) in `channel` (0..3
/// mains, 4 = the aux) at 20 s.
Run run(const GroupModel& g, int channel, double magnitude, std::uint64_t seed, double slope_deg_s2 = 0.0) {
  SensorArray mains(g.h, g.sensors, g.dt_s(), seed);
  SensorArray aux = make_helper_array(g, g.dt_s(), seed + 1000);
  FaultSpec f;
  f.onset_s = 20.0;
  f.magnitude_deg_s = magnitude;
  if (slope_deg_s2 > 0.0) {
    f.type = FaultType::ramp;
    f.slope_deg_s2 = slope_deg_s2;
  }
  if (channel < 4) {
    f.channel = channel;
    mains.add_fault(f, seed);
  } else {
    f.channel = 0;
    aux.add_fault(f, seed);
  }
  FdiPipeline pipe(g, make_strategy_factory(g)());
  Run r;
  double m[4], a[1];
  for (long k = 0; k < 4000; ++k) {
    mains.sample(k, Eigen::Vector3d::Zero(), m);
    aux.sample(k, Eigen::Vector3d::Zero(), a);
    const auto& o = pipe.step(k, m, a);
    if (o.alarm && r.detected_at < 0) r.detected_at = k;
    if (o.isolated_now >= 0) {
      r.all.push_back(o.isolated_now);
      if (r.isolated_at < 0) {
        r.isolated_at = k;
        r.isolated = o.isolated_now;
        r.at_isolation = o.isolation;
      }
    }
    r.helper_fault = r.helper_fault || o.isolation.helper_fault;
  }
  return r;
}
}  // namespace

TEST_CASE("parity_glr loads through the host by config and owns detection", "[parity][plugins]") {
  const GroupModel g = glr_group();
  auto s = make_strategy_factory(g)();
  CHECK(s->name() == "parity_glr");
  CHECK(s->owns_detection());
  GroupModel bad = g;
  for (auto& [k, v] : bad.isolation.params)
    if (k == "window_s") v = "-1";
  CHECK_THROWS_WITH(make_strategy_factory(bad), Catch::Contains("window_s") && Catch::Contains("must be between"));
}

// GIVEN the 4 mains + aux group with the parity strategy, WHEN a 2.8e-4 deg/s step (what the
// thesis reaches only with a 5th main sensor) hits each main in turn, THEN that main is
// isolated, after the onset, and nothing else.
TEST_CASE("parity_glr isolates a 2.8e-4 deg/s step in each main with the aux sensor", "[parity][plugins][isolation]") {
  const GroupModel g = glr_group();
  for (int ch = 0; ch < 4; ++ch) {
    INFO("step in sensor " << ch + 1);
    const Run r = run(g, ch, 2.8e-4, 300 + static_cast<std::uint64_t>(ch));
    CHECK(r.detected_at >= 2000);
    CHECK(r.isolated == ch);
    CHECK(r.isolated_at >= 2000);
    CHECK(r.isolated_at < 2000 + 600);  // within 6 s (1.2-1.8 s on average; docs/parity.md)
    CHECK(r.all.size() == 1);
    // the fault estimate that goes into health: a step, in that sensor, from the onset, its size
    CHECK(r.at_isolation.fault.channel == ch);
    CHECK(r.at_isolation.fault.kind == FaultClass::step);
    CHECK(std::abs(r.at_isolation.fault.onset_k - 2000) <= 2);
    CHECK(r.at_isolation.fault.magnitude == Approx(2.8e-4).epsilon(0.1));
  }
}

// GIVEN a 5e-4 deg/s^2 ramp in sensor 3, THEN it is isolated and estimated as a ramp of about
// that slope, with the onset within half a second.
TEST_CASE("parity_glr estimates a ramp as a ramp, with its slope and onset", "[parity][plugins][estimate]") {
  const GroupModel g = glr_group();
  const Run r = run(g, 2, 0.0, 41, 5e-4);
  REQUIRE(r.isolated == 2);
  CHECK(r.at_isolation.fault.kind == FaultClass::ramp);
  CHECK(r.at_isolation.fault.slope_per_s == Approx(5e-4).epsilon(0.25));
  CHECK(r.at_isolation.fault.onset_k >= 2000);
  CHECK(r.at_isolation.fault.onset_k <= 2050);
}

// GIVEN a 0.01 deg/s step in the aux sensor itself, THEN it is reported as a helper fault and
// no main is isolated; WHEN there is no fault, THEN nothing is detected in 40 s.
TEST_CASE("parity_glr reports an aux fault as an aux fault and raises nothing when healthy", "[parity][plugins]") {
  const GroupModel g = glr_group();
  const Run aux = run(g, 4, 0.01, 77);
  CHECK(aux.helper_fault);
  CHECK(aux.isolated == 4);  // n_main: the helper
  for (int c : aux.all) CHECK(c == 4);
  const Run healthy = run(g, 0, 0.0, 78);
  CHECK(healthy.detected_at < 0);
  CHECK(healthy.all.empty());
}

// The helper-health protocol of the Monte Carlo: GIVEN a step in the aux (fault channel 5 =
// the helper), THEN each run reports the helper after the onset, keeps running to its end, and
// no main is isolated; a main isolated in such a run is counted wrong, not correct.
TEST_CASE("Monte Carlo helper-fault trials: the aux reported, no main isolated", "[parity][plugins][montecarlo]") {
  IsolationTrial t;
  t.group = glr_group();
  t.duration_s = 40.0;
  t.fault.channel = 4;
  t.fault.onset_s = 20.0;
  t.fault.magnitude_deg_s = 0.01;
  auto strategy = make_strategy_factory(t.group)();
  std::vector<IsolationOutcome> outs;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    outs.push_back(run_isolation_trial(t, *strategy, seed));
    CHECK(outs.back().helper_k >= 2000);
    CHECK(outs.back().helper_k < 2000 + 100);  // 0.12 s on average (docs/parity.md)
    CHECK(outs.back().isolated == -1);
  }
  IsolationSummary s = summarize_isolation(t, outs);
  CHECK(s.correct == 5);
  CHECK(s.wrong == 0);
  CHECK(s.false_alarm_runs == 0);
  outs[0].isolated = 2;  // had a main been isolated after the report
  outs[0].isolate_k = 3000;
  outs[1].detect_k = 100;  // had an alarm come before the onset
  s = summarize_isolation(t, outs);
  CHECK(s.correct == 4);
  CHECK(s.wrong == 1);
  CHECK(s.false_alarm_runs == 1);
  CHECK(s.cp_false_alarm.low > 0.0);
}

// Cluster member health: GIVEN the 4 mains + 12-member cluster with parity_glr, WHEN member 3
// steps by 0.25 deg/s at 20 s and main sensor 2 by 0.05 deg/s at 30 s, THEN member 3 alone is
// excluded (and reported in the mask), no main is isolated for it, and the cluster, now 11
// members, still isolates sensor 2; WHEN sensor 4 then steps at 31 s, THEN it is detected at
// once (the calibrated biases are carried over the isolation, not calibrated again for 5 s).
TEST_CASE("parity_glr excludes a faulty cluster member and keeps isolating with the rest", "[parity][plugins][cluster]") {
  const GroupModel g = config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/parity_glr_cluster.yaml");
  REQUIRE(g.helper_count == 12);
  SensorArray mains(g.h, g.sensors, g.dt_s(), 21);
  SensorArray cluster = make_helper_array(g, g.dt_s(), 22);
  FaultSpec member;
  member.channel = 2;
  member.onset_s = 20.0;
  member.magnitude_deg_s = 0.25;
  cluster.add_fault(member, 23);
  FaultSpec main;
  main.channel = 1;
  main.onset_s = 30.0;
  main.magnitude_deg_s = 0.05;
  mains.add_fault(main, 24);
  FaultSpec second = main;
  second.channel = 3;
  second.onset_s = 31.0;
  mains.add_fault(second, 25);
  FdiPipeline pipe(g, make_strategy_factory(g)());
  double m[4], c[12];
  long excluded_at = -1, isolated_at = -1, second_alarm = -1;
  int isolated = -1;
  std::uint64_t mask = 0;
  for (long k = 0; k < 4000; ++k) {
    mains.sample(k, Eigen::Vector3d::Zero(), m);
    cluster.sample(k, Eigen::Vector3d::Zero(), c);
    const auto& o = pipe.step(k, m, c);
    if (!o.ready) continue;
    CHECK(o.isolation.members_excluded);
    mask = o.isolation.helper_good_mask;
    if (excluded_at < 0 && mask != 0xFFFu) excluded_at = k;
    if (o.isolated_now >= 0 && isolated < 0) {
      isolated = o.isolated_now;
      isolated_at = k;
    }
    if (k >= 3100 && o.alarm && second_alarm < 0) second_alarm = k;
  }
  CHECK(mask == (0xFFFu & ~(1u << 2)));  // member 3 out, the other 11 in
  CHECK(excluded_at >= 2000);
  CHECK(excluded_at < 2100);   // within 1 s (0.26 s on average over 300 runs; docs/parity.md)
  CHECK(isolated == 1);        // sensor 2, not the helper
  CHECK(isolated_at >= 3000);
  CHECK(isolated_at < 3100);
  CHECK(second_alarm >= 3100);
  CHECK(second_alarm < 3200);  // within 1 s (the cluster alone checks 3 mains now); not 5 s of calibration
}

// GIVEN the aux group with parity_glr, WHEN sensor 3's samples are missing for 0.5 s (a gap:
// its filter refills, the strategy works on the other channels meanwhile) and a 0.0075 deg/s
// step hits sensor 1 half a second after it is back, THEN the step is detected and sensor 1
// isolated at once: the channel set's calibrated biases are restored on its return, not
// calibrated again (5 s during which the step would have been absorbed into the offset).
TEST_CASE("parity_glr keeps its calibration across a channel's gap", "[parity][plugins][bias]") {
  const GroupModel g = glr_group();
  SensorArray mains(g.h, g.sensors, g.dt_s(), 51);
  SensorArray aux = make_helper_array(g, g.dt_s(), 52);
  FaultSpec f;
  f.channel = 0;
  f.onset_s = 16.0;
  f.magnitude_deg_s = 0.0075;
  mains.add_fault(f, 53);
  FdiPipeline pipe(g, make_strategy_factory(g)());
  double m[4], a[1];
  std::uint8_t present[5] = {1, 1, 1, 1, 1};
  long detected_at = -1, isolated_at = -1;
  int isolated = -1;
  for (long k = 0; k < 2000 && isolated < 0; ++k) {
    mains.sample(k, Eigen::Vector3d::Zero(), m);
    aux.sample(k, Eigen::Vector3d::Zero(), a);
    present[2] = (k >= 1500 && k < 1550) ? 0 : 1;
    const auto& o = pipe.step(k, m, a, present);
    if (k > 1000 && k < 1600) CHECK_FALSE(o.alarm);  // the gap itself raises nothing
    if (o.alarm && detected_at < 0) detected_at = k;
    if (o.isolated_now >= 0) {
      isolated = o.isolated_now;
      isolated_at = k;
    }
  }
  CHECK(detected_at >= 1600);
  CHECK(detected_at < 1605);
  CHECK(isolated == 0);
  CHECK(isolated_at < 1650);
}

// GIVEN parity_glr calibrated on one assembly, WHEN the source restarts (restart_filters, as the
// service does when the aligner resyncs) with a power-cycled assembly (new turn-on biases: the
// aux's differs by about its noise), THEN no alarm is raised: the strategy calibrates again
// rather than testing the new biases against the old offset.
TEST_CASE("parity_glr calibrates again after a source restart", "[parity][plugins][bias]") {
  const GroupModel g = glr_group();
  FdiPipeline pipe(g, make_strategy_factory(g)());
  double m[4], a[1];
  long alarms = 0;
  auto run = [&](std::uint64_t seed, long from, long to) {
    SensorArray mains(g.h, g.sensors, g.dt_s(), seed);
    SensorArray aux = make_helper_array(g, g.dt_s(), seed + 1);
    for (long k = from; k < to; ++k) {
      mains.sample(k, Eigen::Vector3d::Zero(), m);
      aux.sample(k, Eigen::Vector3d::Zero(), a);
      alarms += pipe.step(k, m, a).alarm ? 1 : 0;
    }
    return aux.bias_deg_s()(0);
  };
  const double before = run(61, 0, 1000);
  pipe.restart_filters();
  const double after = run(64, 0, 2000);
  CHECK(std::abs(after - before) > 2.78e-4);  // the new aux bias is more than a noise sigma away
  CHECK(alarms == 0);
}
