// The real-data trial (core/simulation/recording_trial.hpp), its runner and its experiment
// schema, on a synthetic recording with a trivial strategy written here: it accuses the
// channels whose raw value leaves the median of the other units' same axis by more than a
// threshold, and commits after kappa epochs of the same accused set.
#include <catch2/catch.hpp>

#include "recording_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "experiment_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/model/error.hpp"
#include "fdi/simulation/recording_trial.hpp"
#include "real_runner.hpp"
#include "real_tables.hpp"

using namespace fdi;

namespace {

constexpr double kRateHz = 120.0;

// Each unit a few degrees off the body frame, differently, as the real plate's units are (0.8-2.1
// deg): the units disagree by up to ~1.5 deg/s under the synthetic motion, below the strategy's 5.
const double kTiltDeg[4][3] = {{1.0, -2.0, 1.5}, {-1.5, 1.0, 2.0}, {2.0, 1.5, -1.0}, {-0.5, -1.5, -2.5}};

Eigen::Matrix3d body_from_unit(int u) {
  const double d = 3.141592653589793 / 180.0;
  const auto& t = kTiltDeg[u % 4];
  return (Eigen::AngleAxisd(t[2] * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(t[1] * d, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(t[0] * d, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

GroupModel units_group(int units = 4) {
  GroupModel g;
  g.name = "test_units";
  g.sample_rate_hz = kRateHz;
  g.h = MatrixX3(0, 3);
  SensorSpec s;
  s.name = "mems";
  s.noise_sigma_deg_s = 0.07;
  s.range_deg_s = 2000.0;
  for (int u = 0; u < units; ++u) {
    UnitSpec us;
    us.name = "imu" + std::to_string(u + 1);
    us.body_from_unit = body_from_unit(u);
    us.axes = {s, s, s};
    g.add_unit(us);
  }
  return g;
}

/// Every unit sees the same motion (a slow sinusoid per body axis) in its own frame, plus its
/// own offset and noise.
Recording synthetic(int units = 4, double duration_s = 20.0, std::uint64_t seed = 7) {
  Recording r = test::blank_recording("synthetic", units, duration_s, kRateHz);
  Rng rng(seed);
  for (long k = 0; k < r.epochs; ++k) {
    const double t = static_cast<double>(k) / kRateHz;
    Eigen::Vector3d w;
    for (int a = 0; a < 3; ++a) w(a) = 15.0 * std::sin(2.0 * 3.141592653589793 * 0.3 * t + a);
    for (int u = 0; u < units; ++u) {
      const Eigen::Vector3d m = body_from_unit(u).transpose() * w;
      for (int a = 0; a < 3; ++a) r.at(k, u)[a] = m(a) + 0.3 * u - 0.2 * a + 0.05 * rng.normal();
    }
  }
  return r;
}

class JumpStrategy final : public IsolationStrategy {
 public:
  JumpStrategy(const GroupModel& g, double threshold_deg_s, unsigned kappa, bool whole_unit = false,
               long calibration_epochs = 0)
      : g_(g), thr_(threshold_deg_s), kappa_(kappa), whole_unit_(whole_unit), calib_(calibration_epochs) {}
  bool owns_detection() const override { return true; }
  const std::string& name() const override { return name_; }
  void reset() override {
    last_mask_ = 0;
    count_ = 0;
    seen_ = 0;
  }
  bool evaluate(const IsolationEpoch& e, IsolationOutput& o, std::string&) override {
    ++seen_;
    last_k_ = e.k;
    const int n = static_cast<int>(g_.h.rows());
    std::uint64_t mask = 0;
    double worst = 0.0;
    for (int c = 0; c < n; ++c) {
      if (!e.active[c]) continue;
      std::vector<double> others;
      for (std::size_t u = 0; u < g_.units.size(); ++u) {
        const int oc = g_.units[u].first_channel + g_.channel_axis[static_cast<std::size_t>(c)];
        if (oc != c && e.active[oc]) others.push_back(e.main_raw[oc]);
      }
      const std::size_t m = others.size();
      if (m < 2) continue;
      std::sort(others.begin(), others.end());
      const double med = m % 2 ? others[m / 2] : 0.5 * (others[m / 2 - 1] + others[m / 2]);
      const double dev = std::abs(e.main_raw[c] - med);
      worst = std::max(worst, dev);
      if (dev > thr_) mask |= std::uint64_t{1} << c;
    }
    o.fault_detected = mask != 0;
    o.statistic = worst;
    o.threshold = thr_;
    // one culprit: every accused channel in one unit
    int unit = -1;
    for (int c = 0; c < n; ++c)
      if ((mask >> c) & 1U) {
        const int u = g_.channel_unit[static_cast<std::size_t>(c)];
        if (unit >= 0 && u != unit) unit = -2;
        if (unit != -2) unit = u;
      }
    if (unit < 0) {
      count_ = 0;
      last_mask_ = 0;
      return true;
    }
    count_ = mask == last_mask_ ? count_ + 1 : 1;
    last_mask_ = mask;
    o.accused = __builtin_ctzll(mask);
    o.confirmations = count_;
    if (count_ >= kappa_) {
      const std::uint64_t unit_mask = std::uint64_t{7} << g_.units[static_cast<std::size_t>(unit)].first_channel;
      o.isolated = o.accused;  // alone, or with its whole unit
      o.isolated_mask = whole_unit_ ? unit_mask : 0;
      count_ = 0;
      last_mask_ = 0;
    }
    return true;
  }
  bool report(CalibrationReport& r) override {
    if (calib_ <= 0) return false;
    r.state = seen_ < calib_ ? CalibrationState::calibrating : CalibrationState::tracking;
    r.k = last_k_;
    r.entries.clear();
    r.entries.push_back({"bias_deg_s", 0, 0, 0.1 * static_cast<double>(seen_), 0.01});
    return true;
  }

 private:
  GroupModel g_;
  std::string name_ = "jump";
  double thr_;
  unsigned kappa_;
  bool whole_unit_;
  long calib_;
  std::uint64_t last_mask_ = 0;
  unsigned count_ = 0;
  long seen_ = 0;
  long last_k_ = -1;
};

/// Fails on its n-th evaluation.
class FailingStrategy final : public IsolationStrategy {
 public:
  explicit FailingStrategy(long at) : at_(at) {}
  bool owns_detection() const override { return true; }
  const std::string& name() const override { return name_; }
  void reset() override { seen_ = 0; }
  bool evaluate(const IsolationEpoch&, IsolationOutput&, std::string& err) override {
    if (++seen_ < at_) return true;
    err = "lost its state";
    return false;
  }

 private:
  std::string name_ = "failing";
  long at_;
  long seen_ = 0;
};

std::unique_ptr<IsolationStrategy> jump(const GroupModel& g, unsigned kappa = 5, bool whole_unit = false) {
  return std::make_unique<JumpStrategy>(g, 5.0, kappa, whole_unit);
}

RecordingFault step_fault(FaultTarget target, int unit, int axis, double onset_s, double magnitude = 20.0) {
  RecordingFault f;
  f.spec.type = FaultType::step;
  f.spec.onset_s = onset_s;
  f.spec.magnitude_deg_s = magnitude;
  f.target = target;
  f.unit = unit;
  f.axis = axis;
  return f;
}

}  // namespace

TEST_CASE("recording trial: an axis step is isolated kappa epochs after its onset, exactly", "[recording_trial]") {
  const GroupModel g = units_group();
  const Recording r = synthetic();
  const auto f = step_fault(FaultTarget::axis, 2, 1, 10.0);  // unit 3, y: channel 7
  const RecordingOutcome o = run_recording_trial(g, r, jump(g, 5), f, 1);
  CHECK(o.onset_k == 1200);
  CHECK(o.isolate_k == 1200 + 4);  // accused from the onset epoch (raw values), 5 confirmations
  CHECK(o.first_isolated == std::vector<int>{7});
  CHECK(o.correct);
  CHECK_FALSE(o.wrong());
  CHECK_FALSE(o.false_alarm);
  CHECK(o.alarm_k == 1200);
  CHECK(o.epochs == 1205);  // stopped at the first isolation
  CHECK_FALSE(o.strategy_error);

  // the whole recording when asked: the isolation stays, nothing else is committed
  RecordingTrialOptions all;
  all.stop_at_first_isolation = false;
  const RecordingOutcome full = run_recording_trial(g, r, jump(g, 5), f, 1, all);
  CHECK(full.epochs == r.epochs);
  CHECK(full.isolated == std::vector<int>{7});
  CHECK(full.isolations == 1);
  CHECK(full.isolate_k == o.isolate_k);
}

TEST_CASE("recording trial: the recording's unit u feeds the group's unit u, channel first_channel + axis",
          "[recording_trial]") {
  const GroupModel g = units_group();
  const Recording r = synthetic();
  RecordingTrialOptions opt;
  long checked = 0;
  opt.on_epoch = [&](long k, const double* raw, const double* clean, const std::uint8_t* present, const PipelineOutput&) {
    for (int u = 0; u < 4; ++u)
      for (int a = 0; a < 3; ++a) {
        const int c = g.units[static_cast<std::size_t>(u)].first_channel + a;
        if (clean[c] != r.at(k, u)[a] || raw[c] != clean[c] || present[c] != 1) return;
      }
    ++checked;
  };
  const RecordingOutcome o = run_recording_trial(g, r, nullptr, std::nullopt, 1, opt);
  CHECK(checked == r.epochs);
  CHECK(o.epochs == r.epochs);
  CHECK(o.onset_k == -1);
}

TEST_CASE("recording trial: a unit fault is correct only when its three channels are committed at once",
          "[recording_trial]") {
  const GroupModel g = units_group();
  const Recording r = synthetic();
  const auto unit_fault = step_fault(FaultTarget::unit, 1, 0, 8.0);  // unit 2: channels 3, 4, 5
  const RecordingOutcome whole = run_recording_trial(g, r, jump(g, 5, true), unit_fault, 1);
  CHECK(whole.first_isolated == std::vector<int>{3, 4, 5});
  CHECK(whole.correct);
  CHECK(whole.isolate_k == 960 + 4);

  // a strategy that commits the unit's axes one at a time: its first commit is only part of it
  const RecordingOutcome partial = run_recording_trial(g, r, jump(g, 5, false), unit_fault, 1);
  CHECK(partial.first_isolated == std::vector<int>{3});
  CHECK_FALSE(partial.correct);
  CHECK(partial.wrong());
  CHECK(partial.wrong_with_target);

  // an axis fault committed with its whole unit: wrong (two healthy channels lost)
  const auto axis_fault = step_fault(FaultTarget::axis, 1, 2, 8.0);  // channel 5
  const RecordingOutcome over = run_recording_trial(g, r, jump(g, 5, true), axis_fault, 1);
  CHECK(over.first_isolated == std::vector<int>{3, 4, 5});
  CHECK_FALSE(over.correct);
  CHECK(over.wrong_with_target);
}

TEST_CASE("recording trial: a commit before the onset is wrong and a false alarm; too small a fault is missed",
          "[recording_trial]") {
  const GroupModel g = units_group();
  Recording r = synthetic();
  for (long k = 240; k < 260; ++k) r.at(k, 3)[2] += 9.0;  // a healthy glitch in unit 4 z at 2 s
  const RecordingOutcome early = run_recording_trial(g, r, jump(g), step_fault(FaultTarget::axis, 0, 0, 10.0), 1);
  CHECK(early.false_alarm);
  CHECK(early.alarm_k == 240);
  CHECK(early.isolate_k == 244);
  CHECK(early.first_isolated == std::vector<int>{11});
  CHECK(early.wrong());
  CHECK_FALSE(early.wrong_with_target);
  // replayed to the end: two alarm episodes (the glitch, then the fault), two commits
  RecordingTrialOptions all;
  all.stop_at_first_isolation = false;
  const RecordingOutcome full = run_recording_trial(g, r, jump(g), step_fault(FaultTarget::axis, 0, 0, 10.0), 1, all);
  CHECK(full.alarms == 2);
  CHECK(full.isolations == 2);
  CHECK(full.isolated == std::vector<int>{11, 0});

  const RecordingOutcome small = run_recording_trial(g, synthetic(), jump(g), step_fault(FaultTarget::axis, 0, 0, 10.0, 2.0), 1);
  CHECK(small.missed());
  CHECK_FALSE(small.false_alarm);
  CHECK(small.alarm_k == -1);
  CHECK(small.epochs == synthetic().epochs);
}

TEST_CASE("recording trial: dropouts leave the target absent for their duration; the recording's own drops are honoured",
          "[recording_trial]") {
  const GroupModel g = units_group();
  Recording r = synthetic();
  const long own_drop = 600;  // unit 1 drops one sample at 5 s
  r.present[static_cast<std::size_t>(own_drop * 4 + 0)] = 0;
  for (int a = 0; a < 3; ++a) r.at(own_drop, 0)[a] = 0.0;
  RecordingFault f;
  f.dropout = true;
  f.target = FaultTarget::unit;
  f.unit = 2;
  f.spec.onset_s = 10.0;
  f.spec.duration_s = 1.5;
  RecordingTrialOptions opt;
  opt.stop_at_first_isolation = false;
  long absent_target = 0, absent_other = 0, absent_own = 0;
  bool dropped_values_hidden = true;
  opt.on_epoch = [&](long k, const double* raw, const double*, const std::uint8_t* present, const PipelineOutput&) {
    for (int c = 0; c < 12; ++c) {
      if (present[c]) continue;
      if (c >= 6 && c < 9) ++absent_target;
      else if (k == own_drop && c < 3) ++absent_own;
      else ++absent_other;
      dropped_values_hidden = dropped_values_hidden && raw[c] == 0.0;
    }
  };
  // the trivial strategy reads only active channels: a dropout is no fault to it
  const RecordingOutcome o = run_recording_trial(g, r, jump(g), f, 1, opt);
  CHECK(absent_target == 3 * 180);  // 1.5 s at 120 Hz
  CHECK(absent_own == 3);
  CHECK(absent_other == 0);
  CHECK(dropped_values_hidden);
  CHECK(o.onset_k == 1200);
  CHECK(o.missed());
  CHECK(o.alarm_k == -1);

  // permanent (duration 0): absent to the end
  f.spec.duration_s = 0.0;
  absent_target = 0;
  run_recording_trial(g, r, jump(g), f, 1, opt);
  CHECK(absent_target == 3 * (r.epochs - 1200));
}

TEST_CASE("recording trial: a stuck channel holds the last sample it really gave, across a dropped one",
          "[recording_trial]") {
  const GroupModel g = units_group();
  Recording r = synthetic();
  const long onset = 1200;
  r.present[static_cast<std::size_t>((onset - 1) * 4 + 1)] = 0;  // unit 2 drops the epoch before the onset
  for (int a = 0; a < 3; ++a) r.at(onset - 1, 1)[a] = 0.0;
  RecordingFault f;
  f.spec.type = FaultType::stuck;
  f.spec.onset_s = 10.0;
  f.target = FaultTarget::axis;
  f.unit = 1;
  f.axis = 1;  // channel 4
  RecordingTrialOptions opt;
  opt.stop_at_first_isolation = false;
  std::vector<double> held;
  opt.on_epoch = [&](long k, const double* raw, const double*, const std::uint8_t*, const PipelineOutput&) {
    if (k >= onset && k < onset + 5) held.push_back(raw[4]);
  };
  run_recording_trial(g, r, nullptr, f, 1, opt);
  REQUIRE(held.size() == 5);
  for (double v : held) CHECK(v == r.at(onset - 2, 1)[1]);
}

TEST_CASE("recording trial: deterministic per seed; the seed drives the fault's noise", "[recording_trial]") {
  const GroupModel g = units_group();
  const Recording r = synthetic();
  RecordingFault f;
  f.spec.type = FaultType::erratic;
  f.spec.sigma_deg_s = 8.0;
  f.spec.onset_s = 6.0;
  f.target = FaultTarget::unit;
  f.unit = 3;
  auto stream = [&](std::uint64_t seed, RecordingOutcome& o) {
    RecordingTrialOptions opt;
    opt.stop_at_first_isolation = false;
    std::vector<double> s;
    opt.on_epoch = [&](long k, const double* raw, const double*, const std::uint8_t*, const PipelineOutput&) {
      if (k >= 720 && k < 800)
        for (int c = 9; c < 12; ++c) s.push_back(raw[c]);
    };
    o = run_recording_trial(g, r, jump(g, 3), f, seed, opt);
    return s;
  };
  RecordingOutcome a, b, c;
  const auto sa = stream(11, a);
  const auto sb = stream(11, b);
  const auto sc = stream(12, c);
  CHECK(sa == sb);
  CHECK(sa != sc);
  CHECK(a.isolate_k == b.isolate_k);
  CHECK(a.first_isolated == b.first_isolated);
  CHECK(a.alarms == b.alarms);
  // the three axes of the unit get independent streams
  CHECK(std::abs((sa[0] - r.at(720, 3)[0]) - (sa[1] - r.at(720, 3)[1])) > 1e-6);
}

TEST_CASE("recording trial: strategy errors are reported and end a fault run", "[recording_trial]") {
  const GroupModel g = units_group();
  const Recording r = synthetic();
  const RecordingOutcome o = run_recording_trial(g, r, std::make_unique<FailingStrategy>(100), step_fault(FaultTarget::axis, 0, 0, 10.0), 1);
  CHECK(o.strategy_error);
  CHECK(o.error.find("failing: lost its state") != std::string::npos);
  CHECK(o.missed());
  CHECK(o.epochs < r.epochs);
  // without a fault (false-alarm replay) the recording plays to its end
  const RecordingOutcome fa = run_recording_trial(g, r, std::make_unique<FailingStrategy>(100), std::nullopt, 1);
  CHECK(fa.strategy_error);
  CHECK(fa.epochs == r.epochs);
}

TEST_CASE("recording trial: the calibration report is the one at the end of the strategy's calibration",
          "[recording_trial]") {
  const GroupModel g = units_group();
  const Recording r = synthetic();
  RecordingTrialOptions opt;
  opt.capture_calibration = true;
  long first_ready = -1;
  opt.on_epoch = [&](long k, const double*, const double*, const std::uint8_t*, const PipelineOutput& out) {
    if (out.ready && first_ready < 0) first_ready = k;
  };
  const RecordingOutcome o = run_recording_trial(g, r, std::make_unique<JumpStrategy>(g, 5.0, 5, false, 300), std::nullopt, 1, opt);
  REQUIRE(o.has_calibration);
  CHECK(o.calibration.state == CalibrationState::tracking);
  CHECK(o.calibration.k == first_ready + 299);  // its 300th evaluation
  REQUIRE(o.calibration.entries.size() == 1);
  CHECK(o.calibration.entries[0].value == Approx(30.0));
  // a strategy that does not calibrate: nothing
  const RecordingOutcome none = run_recording_trial(g, r, jump(g), std::nullopt, 1, opt);
  CHECK_FALSE(none.has_calibration);
}

TEST_CASE("recording trial: a recording that does not fit the group is a clear error", "[recording_trial]") {
  const GroupModel g = units_group(4);
  try {
    run_recording_trial(g, synthetic(3), nullptr, std::nullopt, 1);
    FAIL("no error");
  } catch (const ModelError& e) {
    CHECK(std::string(e.what()).find("the recording has 3 unit(s), the group 4") != std::string::npos);
  }
  Recording slow = synthetic();
  slow.sample_rate_hz = 100.0;
  CHECK_THROWS_AS(run_recording_trial(g, slow, nullptr, std::nullopt, 1), ModelError);
  Recording dot_clock = synthetic();
  dot_clock.sample_rate_hz = 1e6 / 8333.0;  // a clock tolerance is not a misfit
  CHECK_NOTHROW(run_recording_trial(g, dot_clock, nullptr, std::nullopt, 1));
  CHECK_THROWS_AS(run_recording_trial(g, synthetic(), nullptr, step_fault(FaultTarget::axis, 4, 0, 5.0), 1), ModelError);
  CHECK_THROWS_AS(run_recording_trial(g, synthetic(), nullptr, step_fault(FaultTarget::axis, 0, 3, 5.0), 1), ModelError);
}

TEST_CASE("recording faults: run r draws the same unit, axis and onset for every value of a sweep", "[recording_trial]") {
  RecordingFaultPlan p;
  p.spec.type = FaultType::step;
  p.spec.magnitude_deg_s = 20.0;
  p.onset_start_s = 7.0;
  p.onset_end_margin_s = 4.0;
  bool units_vary = false, axes_vary = false;
  int seen_unit[4] = {0, 0, 0, 0};
  for (std::uint64_t r = 0; r < 200; ++r) {
    const std::uint64_t s = recording_run_seed(1, 3, r);
    const RecordingFault a = draw_recording_fault(p, 4, 30.0, s);
    RecordingFaultPlan q = p;
    q.spec.magnitude_deg_s = 3.0;
    const RecordingFault b = draw_recording_fault(q, 4, 30.0, s);
    CHECK(a.unit == b.unit);
    CHECK(a.axis == b.axis);
    CHECK(a.spec.onset_s == b.spec.onset_s);
    CHECK(b.spec.magnitude_deg_s == 3.0);
    CHECK(a.spec.onset_s >= 7.0);
    CHECK(a.spec.onset_s <= 26.0);
    REQUIRE(a.unit >= 0);
    REQUIRE(a.unit < 4);
    ++seen_unit[a.unit];
    CHECK(a.axis >= 0);
    CHECK(a.axis < 3);
    units_vary = units_vary || a.unit != draw_recording_fault(p, 4, 30.0, recording_run_seed(1, 3, 0)).unit;
    axes_vary = axes_vary || a.axis != draw_recording_fault(p, 4, 30.0, recording_run_seed(1, 3, 0)).axis;
    // fixing the unit leaves the onset and axis as they were
    RecordingFaultPlan fixed = p;
    fixed.unit = 2;
    const RecordingFault c = draw_recording_fault(fixed, 4, 30.0, s);
    CHECK(c.unit == 2);
    CHECK(c.spec.onset_s == a.spec.onset_s);
    CHECK(c.axis == a.axis);
  }
  CHECK(units_vary);
  CHECK(axes_vary);
  for (int n : seen_unit) CHECK(n > 25);
  // the onset is drawn independently of the unit: each unit sees onsets across the window
  for (int u = 0; u < 4; ++u) {
    double lo = 1e9, hi = -1e9;
    for (std::uint64_t r = 0; r < 200; ++r) {
      const RecordingFault a = draw_recording_fault(p, 4, 30.0, recording_run_seed(1, 3, r));
      if (a.unit != u) continue;
      lo = std::min(lo, a.spec.onset_s);
      hi = std::max(hi, a.spec.onset_s);
    }
    CHECK(hi - lo > 15.0);
  }
  // the seed depends on the recording and the run
  CHECK(recording_run_seed(1, 0, 1) != recording_run_seed(1, 1, 0));
  CHECK_THROWS_AS(draw_recording_fault(p, 4, 10.0, 1), ModelError);
}

// ---- the runner and its tables -------------------------------------------------------------

namespace {

config::ExperimentConfig real_experiment(config::Protocol protocol, int n_recordings) {
  config::ExperimentConfig e;
  e.name = "synthetic_real";
  e.group = units_group();
  e.group.isolation.plugin = "jump";
  e.protocol = protocol;
  for (int j = 0; j < n_recordings; ++j) e.recordings.push_back({"memory/" + std::to_string(j), {}, "test.yaml:" + std::to_string(j + 1)});
  if (protocol == config::Protocol::isolation) {
    RecordingFaultPlan p;
    p.spec.type = FaultType::step;
    p.spec.magnitude_deg_s = 20.0;
    p.target = FaultTarget::axis;
    p.onset_start_s = 7.0;
    p.onset_end_margin_s = 4.0;
    e.recording_fault = p;
    e.sweep_parameter = "magnitude_deg_s";
    e.sweep_values = {20.0, 2.0};
  }
  return e;
}

std::vector<Recording> recordings(int n) {
  std::vector<Recording> out;
  for (int j = 0; j < n; ++j) {
    out.push_back(synthetic(4, 16.0 + 4.0 * j, 100 + static_cast<std::uint64_t>(j)));
    out.back().name = "synthetic_" + std::to_string(j + 1);
  }
  return out;
}

StrategyFactory jump_factory(const GroupModel& g, long calibration_epochs = 0) {
  return [g, calibration_epochs] { return std::make_unique<JumpStrategy>(g, 5.0, 5, false, calibration_epochs); };
}

}  // namespace

TEST_CASE("real-data runner: the same tables on 1, 2 and 3 threads; rates and delays per swept value", "[recording_trial]") {
  auto e = real_experiment(config::Protocol::isolation, 3);
  e.recording_fault->unit = 0;  // unit 1, axis and onset drawn
  auto recs = recordings(3);
  // a healthy glitch at 10 s in unit 4 z: a run whose onset comes later loses that channel first
  // (wrong, and a false alarm): the tables depend on every run's draw
  for (auto& r : recs)
    for (long k = 1200; k < 1220; ++k) r.at(k, 3)[2] += 9.0;
  mc::RealRunSettings s;
  s.runs_per_recording = 12;
  s.seed = 5;
  std::vector<std::string> csv;
  std::vector<std::string> md;
  std::vector<double> data_s;
  for (int threads : {1, 2, 3}) {
    s.threads = threads;
    const mc::RealResult r = mc::run_real_experiment(e, recs, jump_factory(e.group), s);
    csv.push_back(mc::real_isolation_csv(e, r).to_string());
    md.push_back(mc::real_isolation_markdown(e, r, s));
    data_s.push_back(r.data_s);
    CHECK(r.trials == 2 * 3 * 12);
    REQUIRE(r.rows.size() == 2);
    // 20 deg/s: isolated exactly, 5 epochs after onset (the onset epoch counts), unless the
    // glitch came first
    const auto& big = r.rows[0];
    CHECK(big.runs == 36);
    CHECK(big.correct > 5);
    CHECK(big.wrong > 5);
    CHECK(big.correct + big.wrong == 36);
    CHECK(big.false_alarms >= big.wrong);  // (an onset during the glitch: caught after it, correct)
    CHECK(big.delays_s.size() == static_cast<std::size_t>(big.correct));
    CHECK(big.delays_s.front() == Approx(5.0 / kRateHz));
    CHECK(mc::delay_stats(big.delays_s).median == Approx(5.0 / kRateHz));  // an onset in the glitch waits for its end
    // 2 deg/s: below the strategy's threshold; only the glitch is committed, after or before the onset
    const auto& small = r.rows[1];
    CHECK(small.correct == 0);
    CHECK(small.wrong == 36);
    CHECK(small.false_alarms == big.false_alarms);  // the same onsets for both values
    CHECK(small.false_alarms < 36);
  }
  CHECK(csv[0] == csv[1]);
  CHECK(csv[0] == csv[2]);
  CHECK(md[0] == md[1]);
  CHECK(md[0] == md[2]);
  CHECK(data_s[0] == data_s[1]);
  CHECK(data_s[0] == data_s[2]);
  CHECK(csv[0].find("synthetic_real,jump,test_units,step,axis,imu1,random,magnitude_deg_s,20,3,36,") != std::string::npos);
  CHECK(md[0].find("| 2 | 36 | 0.00 [0.00, 9.74] | 100.00 [90.26, 100.00] | 0 | 0.00 [0.00, 9.74] |") != std::string::npos);

  // another seed: other onsets, other runs
  s.threads = 2;
  s.seed = 6;
  const mc::RealResult other = mc::run_real_experiment(e, recs, jump_factory(e.group), s);
  CHECK(other.data_s != data_s[0]);
}

TEST_CASE("real-data runner: common random numbers, each run of a recording sees one onset and target for every value",
          "[recording_trial]") {
  auto e = real_experiment(config::Protocol::isolation, 2);
  e.sweep_values = {20.0, 30.0};  // both caught at once: the replay ends at the same epoch when the onsets agree
  const auto recs = recordings(2);
  mc::RealRunSettings s;
  s.runs_per_recording = 10;
  s.threads = 2;
  const mc::RealResult r = mc::run_real_experiment(e, recs, jump_factory(e.group), s);
  REQUIRE(r.rows.size() == 2);
  CHECK(r.rows[0].correct == 20);
  CHECK(r.rows[1].correct == 20);
  // the same per-run epochs replayed for both values: the data seconds split evenly
  double first = 0.0;
  for (std::size_t j = 0; j < recs.size(); ++j)
    for (long run = 0; run < 10; ++run) {
      const RecordingFault f = draw_recording_fault(*e.recording_fault, 4, recs[j].duration_s(), recording_run_seed(1, j, static_cast<std::uint64_t>(run)));
      first += static_cast<double>(onset_index(f.spec.onset_s, 1.0 / kRateHz) + 5) / kRateHz;  // to the isolation
    }
  CHECK(r.data_s == Approx(2.0 * first));
}

TEST_CASE("real-data runner: the false-alarm protocol replays each recording once; calibration reports per recording",
          "[recording_trial]") {
  const auto e = real_experiment(config::Protocol::false_alarm, 3);
  auto recs = recordings(3);
  for (long k = 600; k < 620; ++k) recs[1].at(k, 2)[0] += 9.0;  // one healthy glitch in recording 2
  for (long k = 800; k < 820; ++k) recs[2].at(k, 0)[1] += 9.0;  // two in recording 3
  for (long k = 1400; k < 1420; ++k) recs[2].at(k, 1)[2] += 9.0;
  mc::RealRunSettings s;
  s.threads = 2;
  const mc::RealResult r = mc::run_real_experiment(e, recs, jump_factory(e.group, 240), s);
  REQUIRE(r.replays.size() == 3);
  CHECK(r.trials == 3);
  CHECK(r.replays[0].outcome.alarms == 0);
  CHECK(r.replays[1].outcome.alarms == 1);
  CHECK(r.replays[1].outcome.isolations == 1);
  CHECK(r.replays[1].outcome.isolated == std::vector<int>{6});
  CHECK(r.replays[2].outcome.alarms == 2);
  CHECK(r.replays[2].outcome.isolated == std::vector<int>{1, 5});
  CHECK(r.data_s == Approx(16.0 + 20.0 + 24.0));
  const std::string csv = mc::real_false_alarm_csv(e, r).to_string();
  INFO(csv);
  CHECK(csv.find("synthetic_real,jump,test_units,synthetic_2,memory,20.000,1,180.000,1,7,5.000,5.033,no,1,") != std::string::npos);
  // total: 60 s, 3 alarms, 2 of 3 recordings = 66.67 % [9.43, 99.16]
  CHECK(csv.find("synthetic_real,jump,test_units,total,,60.000,3,180.000,3,,,,0,2,66.67,9.43,99.16,2,66.67,9.43,99.16") !=
        std::string::npos);
  const std::string md = mc::real_false_alarm_markdown(e, r, s);
  CHECK(md.find("| synthetic_2 | 20.0 | 1 | 1 | 5.000 | unit imu3 x |  |") != std::string::npos);
  CHECK(md.find("| synthetic_3 | 24.0 | 2 | 2 | 6.667 | unit imu1 y, unit imu2 z |  |") != std::string::npos);
  CHECK(md.find("| **total** | 60.0 (0.017 h) | 3 (180.00 /h) | 3 (180.00 /h) | | | 0 |") != std::string::npos);
  CHECK(md.find("Recordings with an alarm: 2 of 3 = 66.67 [9.43, 99.16] %") != std::string::npos);
  const std::string cal = mc::real_calibration_csv(e, r).to_string();
  CHECK(cal.find("synthetic_real,synthetic_1,tracking,") != std::string::npos);
  CHECK(cal.find(",bias_deg_s,1,imu1,1,unit imu1 x,24,0.01") != std::string::npos);  // 240 evaluations x 0.1
  CHECK(mc::real_timing(r).find("3 replay(s), 60.0 s of data replayed") != std::string::npos);
}

TEST_CASE("real-data tables: delay statistics", "[recording_trial]") {
  std::vector<double> d;
  for (int i = 1; i <= 20; ++i) d.push_back(i);
  const mc::DelayStats s = mc::delay_stats(d);
  CHECK(s.n == 20);
  CHECK(s.mean == Approx(10.5));
  CHECK(s.median == Approx(10.5));
  CHECK(s.p95 == Approx(19.0));  // nearest rank: the 19th of 20
  CHECK(s.max == Approx(20.0));
  CHECK(mc::delay_stats({3.0}).p95 == Approx(3.0));
  CHECK(mc::delay_stats({1.0, 2.0, 7.0}).median == Approx(2.0));
  CHECK(std::isnan(mc::delay_stats({}).mean));
}

// ---- the experiment schema -----------------------------------------------------------------

namespace {

std::string real_yaml(const std::string& fault, const std::string& extra = "", const std::string& protocol = "isolation",
                      int units = 4) {
  const std::string src = FDI_SOURCE_DIR;
  std::string y = "experiment:\n"                                   // 1
                  "  name: real_test\n"                             // 2
                  "  protocol: " + protocol + "\n"                  // 3
                  "  group:\n"                                      // 4
                  "    name: units\n"                               // 5
                  "    sample_rate_hz: 120\n"                       // 6
                  "    units:\n";                                   // 7
  for (int u = 0; u < units; ++u)                                   // 8..
    y += "      - {name: imu" + std::to_string(u + 1) + ", model: " + src + "/configs/sensors/xsens_dot_gyro.yaml}\n";
  y += "    isolation: {plugin: jump, calibration_s: 6}\n"
       "  recording_format: " + src + "/configs/recordings/quadrotor_mimu_paths.yaml\n"
       "  recordings:\n"
       "    - " + src + "/data/quadrotor-mimu/horizontal/path_1\n"
       "    - " + src + "/data/quadrotor-mimu/horizontal/path_1?\n" + extra;
  if (!fault.empty()) y += "  fault:\n" + fault;
  return y;
}

config::ConfigError real_error(const std::string& yaml) {
  try {
    config::parse_experiment(yaml, "real.yaml");
  } catch (const config::ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError");
  return config::ConfigError("", 0, "", "");
}

}  // namespace

TEST_CASE("real-data experiments: recordings, the fault entry, its sweep", "[recording_trial]") {
  // 4 units: lines 8-11; isolation 12, format 13, recordings 14-16, fault from 17
  const auto e = config::parse_experiment(real_yaml("    type: step\n"              // 18
                                                    "    target: axis\n"            // 19
                                                    "    axis: y\n"                 // 20
                                                    "    onset_window_s: [7, 4]\n"  // 21
                                                    "    magnitude_deg_s: [20, 10, 3]\n"),
                                          "real.yaml");
  CHECK(e.real_data());
  CHECK(e.recordings.size() == 11);  // path_1 and path_10 .. path_19
  CHECK(e.recordings[0].path.find("path_1") != std::string::npos);
  CHECK(e.recordings[0].format.name == "quadrotor_mimu_paths");
  CHECK(e.runs_per_recording == 40);
  REQUIRE(e.recording_fault);
  CHECK(e.recording_fault->target == FaultTarget::axis);
  CHECK(e.recording_fault->unit == -1);
  CHECK(e.recording_fault->axis == 1);
  CHECK(e.recording_fault->onset_start_s == 7.0);
  CHECK(e.recording_fault->onset_end_margin_s == 4.0);
  CHECK(e.sweep_parameter == "magnitude_deg_s");
  CHECK(e.sweep_values == std::vector<double>{20, 10, 3});
  CHECK(e.fault_source == "real.yaml:18");  // the entry's first line

  const auto d = config::parse_experiment(real_yaml("    type: dropout\n    target: unit\n    unit: 3\n    onset_window_s: [6, 0]\n"
                                                    "    duration_s: [0.5, 2]\n",
                                                    "  runs_per_recording: 7\n"),
                                          "real.yaml");
  CHECK(d.recording_fault->dropout);
  CHECK(d.recording_fault->unit == 2);
  CHECK(d.runs_per_recording == 7);
  CHECK(d.sweep_parameter == "duration_s");

  const auto fa = config::parse_experiment(real_yaml("", "", "false_alarm"), "real.yaml");
  CHECK(fa.real_data());
  CHECK_FALSE(fa.recording_fault);
}

TEST_CASE("real-data experiments: config errors name file:line and the key", "[recording_trial]") {
  SECTION("an onset window that starts inside the strategy's calibration") {
    const auto err = real_error(real_yaml("    type: step\n    target: axis\n    onset_window_s: [5, 4]\n    magnitude_deg_s: 10\n"));
    CHECK(err.file() == "real.yaml");
    CHECK(err.line() == 20);
    CHECK(err.key() == "experiment.fault.onset_window_s[0]");
    CHECK(std::string(err.what()).find("calibration_s: 6 at real.yaml:12") != std::string::npos);
  }
  SECTION("an unknown target") {
    const auto err = real_error(real_yaml("    type: step\n    target: wing\n    onset_window_s: [7, 4]\n"));
    CHECK(err.line() == 19);
    CHECK(err.key() == "experiment.fault.target");
    CHECK(std::string(err.what()).find("unknown target 'wing' (expected axis or unit)") != std::string::npos);
  }
  SECTION("an axis for a unit fault, an unknown axis, a unit beyond the group") {
    CHECK(real_error(real_yaml("    type: stuck\n    target: unit\n    axis: x\n    onset_window_s: [7, 4]\n")).line() == 20);
    CHECK(real_error(real_yaml("    type: stuck\n    target: axis\n    axis: w\n    onset_window_s: [7, 4]\n")).key() ==
          "experiment.fault.axis");
    CHECK(real_error(real_yaml("    type: stuck\n    target: axis\n    unit: 5\n    onset_window_s: [7, 4]\n")).line() == 20);
  }
  SECTION("a window that is not [start_s, end_margin_s]; a parameter of another mode; an unknown mode") {
    CHECK(real_error(real_yaml("    type: stuck\n    target: axis\n    onset_window_s: 7\n")).line() == 20);
    CHECK(real_error(real_yaml("    type: stuck\n    target: axis\n    onset_window_s: [7, 4]\n    magnitude_deg_s: 3\n")).line() == 21);
    CHECK(real_error(real_yaml("    type: melt\n    target: axis\n    onset_window_s: [7, 4]\n")).line() == 18);
  }
  SECTION("keys of simulated experiments, runs for a false-alarm replay, a fault without a window") {
    CHECK(real_error(real_yaml("", "  duration_s: 60\n", "false_alarm")).key() == "experiment.duration_s");
    CHECK(real_error(real_yaml("", "  runs_per_recording: 3\n", "false_alarm")).line() == 17);
    CHECK(real_error(real_yaml("    type: step\n    target: axis\n    magnitude_deg_s: 3\n")).key() ==
          "experiment.fault.onset_window_s");
    CHECK(real_error(real_yaml("", "", "detection")).key() == "experiment.protocol");
  }
  SECTION("a format with another number of units than the group") {
    const auto err = real_error(real_yaml("", "", "false_alarm", 5));
    CHECK(err.line() == 16);  // the first entry (5 unit lines push it down by one)
    CHECK(std::string(err.what()).find("has 4 unit(s) (format 'quadrotor_mimu_paths'), group 'units' 5") != std::string::npos);
  }
}

TEST_CASE("real-data experiments: when every recording is too short for the onset window, an error names the fault entry",
          "[recording_trial]") {
  auto e = config::parse_experiment(real_yaml("    type: step\n    target: axis\n    onset_window_s: [7, 14]\n    magnitude_deg_s: 10\n"),
                                    "real.yaml");
  e.recordings.resize(1);  // path_1: 20.5 s, shorter than 7 + 14 s
  try {
    mc::load_experiment_recordings(e, 1);
    FAIL("no error");
  } catch (const config::ConfigError& err) {
    CHECK(err.file() == "real.yaml");
    CHECK(err.line() == 18);
    CHECK(err.key() == "experiment.fault.onset_window_s");
    CHECK(std::string(err.what()).find("recording 'path_1'") != std::string::npos);
    CHECK(std::string(err.what()).find("too short") != std::string::npos);
  }
  e.recording_fault->onset_end_margin_s = 4.0;
  const auto recs = mc::load_experiment_recordings(e, 1);
  REQUIRE(recs.recordings.size() == 1);
  CHECK(recs.skipped.empty());
  CHECK(recs.recordings[0].epochs == 2461);
}

TEST_CASE("real-data experiments: a recording too short for the onset window is skipped with its reason, the others run",
          "[recording_trial]") {
  auto e = config::parse_experiment(real_yaml("    type: step\n    target: axis\n    onset_window_s: [7, 0]\n    magnitude_deg_s: 10\n"),
                                    "real.yaml");
  const auto all = mc::load_experiment_recordings(e, 2);
  REQUIRE(all.skipped.empty());
  REQUIRE(all.recordings.size() >= 3);
  double shortest = 1e9, longest = 0.0;
  for (const auto& r : all.recordings) {
    shortest = std::min(shortest, r.duration_s());
    longest = std::max(longest, r.duration_s());
  }
  REQUIRE(longest > shortest + 0.5);
  // onsets from 7 s to (a length between the shortest and the longest) - 7 s before the end
  const double cut_s = 0.5 * (shortest + longest);
  REQUIRE(cut_s > 7.0);
  e.recording_fault->onset_end_margin_s = cut_s - 7.0;
  const auto some = mc::load_experiment_recordings(e, 2);
  CHECK(!some.skipped.empty());
  CHECK(!some.recordings.empty());
  CHECK(some.recordings.size() + some.skipped.size() == all.recordings.size());
  for (const auto& r : some.recordings) CHECK(r.duration_s() >= cut_s);
  for (const auto& k : some.skipped) {
    CHECK(k.reason.find("too short for onsets") != std::string::npos);
    CHECK(!k.path.empty());
    const auto it = std::find_if(all.recordings.begin(), all.recordings.end(), [&](const Recording& r) { return r.name == k.name; });
    REQUIRE(it != all.recordings.end());
    CHECK(it->duration_s() < cut_s);
  }
  CHECK(mc::skipped_lines(some.skipped, "  ").find("  skipped recording '" + some.skipped.front().name + "' (") == 0);
}
