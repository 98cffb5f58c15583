#include <catch2/catch.hpp>

#include "fdi/config/group_config.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "runner.hpp"

using namespace fdi;

namespace {
GroupModel group(const char* name) {
  return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/" + name + ".yaml");
}

DetectionTrial step_trial(double magnitude, double duration_s = 30.0) {
  DetectionTrial t;
  t.group = group("four_main");
  t.duration_s = duration_s;
  FaultSpec f;
  f.type = FaultType::step;
  f.channel = 0;
  f.onset_s = 10.0;
  f.magnitude_deg_s = magnitude;
  t.fault = f;
  t.taus_deg_s = {1e-4, 4e-5};
  return t;
}
}  // namespace

TEST_CASE("Monte Carlo runs are deterministic per seed whatever the thread count", "[montecarlo]") {
  const std::vector<DetectionTrial> trials = {step_trial(3e-5), step_trial(6e-5)};
  const auto one = mc::run_trials(trials, 24, 5, 1);
  const auto two = mc::run_trials(trials, 24, 5, 2);
  const auto three = mc::run_trials(trials, 24, 5, 3);
  const auto other = mc::run_trials(trials, 24, 6, 2);
  bool differs = false;
  for (std::size_t j = 0; j < trials.size(); ++j)
    for (std::size_t r = 0; r < 24; ++r) {
      CHECK(one[j][r].first_alarm_k == two[j][r].first_alarm_k);
      CHECK(one[j][r].first_alarm_k == three[j][r].first_alarm_k);
      CHECK(one[j][r].max_statistic == two[j][r].max_statistic);  // bit-identical
      differs = differs || one[j][r].max_statistic != other[j][r].max_statistic;
    }
  CHECK(differs);
}

TEST_CASE("detection delay counts the onset sample: the fastest detection reads 0.03 s", "[montecarlo]") {
  // A 0.1 deg/s^2 ramp and a 5e-4 deg/s step at tau = 1e-4 are caught on the second
  // sample after onset, as in tables A.5 and A.1 (0.0300 s, std 0).
  DetectionTrial ramp = step_trial(0.0);
  ramp.fault->type = FaultType::ramp;
  ramp.fault->slope_deg_s2 = 0.1;
  ramp.taus_deg_s = {1e-4};
  const auto out = mc::run_trials({ramp, step_trial(5e-4)}, 20, 1, 2);
  const auto s_ramp = summarize_detection(ramp, out[0], 0);
  CHECK(s_ramp.detections == 20);
  CHECK(s_ramp.delay_s.mean() == Approx(0.03));
  CHECK(s_ramp.delay_s.stddev() == Approx(0.0).margin(1e-12));
  CHECK(s_ramp.magnitude_at_detection_deg_s.mean() == Approx(3e-3));  // slope x delay
  const auto s_step = summarize_detection(step_trial(5e-4), out[1], 0);
  CHECK(s_step.delay_s.mean() == Approx(0.03));
  CHECK(detection_delay_s(2002, 2000, 0.01) == Approx(0.03));
}

TEST_CASE("false-alarm trials: a healthy group alarms only for tau below its noise", "[montecarlo]") {
  DetectionTrial t;
  t.group = group("four_main");
  t.duration_s = 60.0;
  t.taus_deg_s = {1e-4, 1e-5, 1e-7};
  const auto out = mc::run_trials({t}, 10, 3, 2);
  const auto high = summarize_detection(t, out[0], 0);
  const auto low = summarize_detection(t, out[0], 2);
  CHECK(high.detections == 0);
  CHECK(low.detections == 10);
  CHECK(low.cp.low * 100 == Approx(69.15).margin(0.01));  // CP of 10/10
  for (const auto& o : out[0]) {
    CHECK(o.max_statistic > 1e-7);
    CHECK(o.max_statistic < 1e-4);
  }
}

TEST_CASE("alarms before the onset are counted apart from detections", "[montecarlo]") {
  DetectionTrial t = step_trial(1e-3);
  t.taus_deg_s = {1e-7};  // below the noise: alarms at once, before the fault
  const auto out = mc::run_trials({t}, 5, 1, 1);
  const auto s = summarize_detection(t, out[0], 0);
  CHECK(s.pre_onset_alarms == 5);
  CHECK(s.detections == 5);
  CHECK(s.delay_s.mean() == Approx(0.01));  // stat > tau already on the onset sample
}

TEST_CASE("a step is detected more often the larger it is (GENERATE sweep)", "[montecarlo]") {
  const double mag = GENERATE(2e-5, 1e-4);
  const DetectionTrial t = step_trial(mag);
  const auto out = mc::run_trials({t}, 30, 11, 2);
  const auto s = summarize_detection(t, out[0], 1);  // tau = 4e-5
  if (mag == 1e-4) {
    CHECK(s.detections == 30);
    CHECK(s.delay_s.mean() < 0.06);
  } else {
    CHECK(s.detections < 30);
  }
}
