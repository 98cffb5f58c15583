// UnitArrayMonitor (the imu_array strategy's core), groups of 3-axis units in the model and the
// config, the pipeline committing a whole unit, and the plugin on a real recorded flight.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fdi/config/group_config.hpp"
#include "fdi/config/wire_group.hpp"
#include "fdi/model/error.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/runtime/pipeline.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/runtime/unit_array.hpp"
#include "fdi/simulation/recording_trial.hpp"

using namespace fdi;

namespace {

constexpr double kRate = 120.0;
constexpr double kPi = 3.14159265358979323846;

// The body rate of a manoeuvring vehicle [deg/s] at time t [s].
Eigen::Vector3d body_rate(double t) {
  return {100.0 * std::sin(2 * kPi * 0.7 * t), 80.0 * std::sin(2 * kPi * 1.1 * t + 1.0), 50.0 * std::sin(2 * kPi * 0.3 * t)};
}

// Four co-aligned units: unit u sees the rate `lag_samples[u]` samples late, plus its bias and
// white noise. Row k = 12 values (unit-major).
struct Synthetic {
  std::vector<double> lag_samples = {0.0, 2.5, -1.0, 0.0};
  std::vector<double> bias = {1.5, -2.0, 0.7, 2.8, -0.4, 1.1, -1.2, 0.3, -2.6, 0.9, 2.2, -0.8};
  double noise = 1.0;
  std::vector<double> rows(long epochs, unsigned seed) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, noise);
    std::vector<double> out(static_cast<std::size_t>(epochs) * 12);
    for (long k = 0; k < epochs; ++k)
      for (int u = 0; u < 4; ++u) {
        const Eigen::Vector3d w = body_rate((static_cast<double>(k) - lag_samples[static_cast<std::size_t>(u)]) / kRate);
        for (int a = 0; a < 3; ++a)
          out[static_cast<std::size_t>(k * 12 + 3 * u + a)] = w(a) + bias[static_cast<std::size_t>(3 * u + a)] + n(rng);
      }
    return out;
  }
};

MatrixX3 coaligned(int units) {
  MatrixX3 h(3 * units, 3);
  for (int c = 0; c < 3 * units; ++c) h.row(c) = Eigen::RowVector3d::Unit(c % 3);
  return h;
}
std::vector<int> unit_of(int units) {
  std::vector<int> u;
  for (int c = 0; c < 3 * units; ++c) u.push_back(c / 3);
  return u;
}

struct RunResult {
  long first_alarm = -1, isolate_k = -1;
  std::uint64_t mask = 0;
  FaultClass kind = FaultClass::none;
  std::vector<CalibrationEntry> calibration;  // at the end
  CalibrationState state_at_alarm = CalibrationState::none;
};

// Streams rows through a monitor; `fault(k, row)` may change a row. Stops at the first isolation.
template <class Fault>
RunResult run(UnitArrayMonitor& m, const std::vector<double>& rows, Fault fault) {
  RunResult r;
  const long epochs = static_cast<long>(rows.size() / 12);
  std::vector<std::uint8_t> active(12, 1);
  std::vector<double> row(12);
  for (long k = 0; k < epochs; ++k) {
    for (int c = 0; c < 12; ++c) row[static_cast<std::size_t>(c)] = rows[static_cast<std::size_t>(k * 12 + c)];
    fault(k, row);
    const ArrayDecision& d = m.step(k, row.data(), active.data());
    if (d.fault_detected && r.first_alarm < 0) {
      r.first_alarm = k;
      r.state_at_alarm = m.state();
    }
    if (d.isolated >= 0) {
      r.isolate_k = k;
      r.mask = d.isolated_mask;
      r.kind = d.fault.kind;
      break;
    }
  }
  m.report(r.calibration);
  return r;
}

double entry(const std::vector<CalibrationEntry>& es, const std::string& name, int unit, int channel, double* sigma = nullptr) {
  for (const auto& e : es)
    if (e.name == name && e.unit == unit && e.channel == channel) {
      if (sigma) *sigma = e.sigma;
      return e.value;
    }
  FAIL("no calibration entry " << name << " unit " << unit << " channel " << channel);
  return 0.0;
}

// Four co-aligned units built in code, as a config would (no thesis filters).
GroupModel four_units() {
  GroupModel g;
  g.name = "units";
  g.sample_rate_hz = 120;
  g.filters = {1, 1.0, 0};
  SensorSpec s;
  s.noise_sigma_deg_s = 0.1;
  s.range_deg_s = 2000;
  for (int u = 0; u < 4; ++u) {
    UnitSpec spec;
    spec.name = "u" + std::to_string(u);
    spec.axes.fill(s);
    g.add_unit(spec);
  }
  return g;
}

ArraySettings settings() {
  ArraySettings s;
  s.calibration_s = 6.0;
  return s;
}

}  // namespace

TEST_CASE("UnitArrayMonitor calibrates the units' time offsets and biases on healthy data", "[unit_array]") {
  GIVEN("four co-aligned units, one 2.5 samples late and one 1 sample early, with biases and noise") {
    const Synthetic syn;
    UnitArrayMonitor m(coaligned(4), unit_of(4), kRate, settings());
    WHEN("10 s of healthy data are streamed") {
      const RunResult r = run(m, syn.rows(static_cast<long>(10 * kRate), 3), [](long, std::vector<double>&) {});
      THEN("each time offset is found within a tenth of a sample, with its uncertainty") {
        double s1 = 0;
        CHECK(entry(r.calibration, "time_offset_s", 1, -1, &s1) * kRate == Approx(2.5).margin(0.1));
        CHECK(entry(r.calibration, "time_offset_s", 2, -1) * kRate == Approx(-1.0).margin(0.1));
        CHECK(entry(r.calibration, "time_offset_s", 3, -1) * kRate == Approx(0.0).margin(0.1));
        CHECK(s1 > 0.0);
        CHECK(s1 * kRate < 0.1);
      }
      THEN("each bias relative to the array is found within 0.2 deg/s") {
        for (int c = 0; c < 12; ++c) {
          double mean_axis = 0;
          for (int u = 0; u < 4; ++u) mean_axis += syn.bias[static_cast<std::size_t>(3 * u + c % 3)] / 4.0;
          const double want = syn.bias[static_cast<std::size_t>(c)] - mean_axis;
          CHECK(entry(r.calibration, "bias_deg_s", c / 3, c) == Approx(want).margin(0.2));
        }
      }
      THEN("the noise seen is reported, nothing fired, and the state is tracking") {
        // leave-one-unit-out residual of white noise 1: sqrt(1 + 1/3)
        CHECK(entry(r.calibration, "noise_sigma_deg_s", 0, 0) == Approx(std::sqrt(4.0 / 3.0)).epsilon(0.15));
        CHECK(r.first_alarm < 0);
        CHECK(m.state() == CalibrationState::tracking);
      }
    }
  }
}

TEST_CASE("UnitArrayMonitor isolates a step in one axis as that channel", "[unit_array]") {
  const Synthetic syn;
  const auto rows = syn.rows(static_cast<long>(20 * kRate), 5);
  const double magnitude = GENERATE(10.0, 5.0);
  const int channel = GENERATE(4, 9);  // imu2 y, imu4 x
  UnitArrayMonitor m(coaligned(4), unit_of(4), kRate, settings());
  const long onset = static_cast<long>(10 * kRate);
  const RunResult r = run(m, rows, [&](long k, std::vector<double>& row) {
    if (k >= onset) row[static_cast<std::size_t>(channel)] += magnitude;
  });
  REQUIRE(r.isolate_k >= onset);
  CHECK(r.mask == (std::uint64_t{1} << channel));
  // 6 deg of integrated disagreement: 0.6 s at 10 deg/s, 1.2 s at 5 deg/s, plus the confirmation
  const double delay_s = static_cast<double>(r.isolate_k - onset + 1) / kRate;
  CHECK(delay_s < 6.0 / magnitude + 0.2);
  CHECK(delay_s > 6.0 / magnitude * 0.7);
  CHECK(r.state_at_alarm == CalibrationState::frozen);  // calibration held while the fault is on
}

TEST_CASE("UnitArrayMonitor isolates a whole unit when all its axes fail", "[unit_array]") {
  const Synthetic syn;
  const auto rows = syn.rows(static_cast<long>(20 * kRate), 7);
  const long onset = static_cast<long>(10 * kRate);
  SECTION("a frozen unit (every axis holds its last value) is isolated at once, as a unit") {
    UnitArrayMonitor m(coaligned(4), unit_of(4), kRate, settings());
    std::vector<double> held(3);
    const RunResult r = run(m, rows, [&](long k, std::vector<double>& row) {
      for (int a = 0; a < 3; ++a) {
        if (k < onset) held[static_cast<std::size_t>(a)] = row[static_cast<std::size_t>(6 + a)];
        else row[static_cast<std::size_t>(6 + a)] = held[static_cast<std::size_t>(a)];
      }
    });
    REQUIRE(r.isolate_k >= onset);
    CHECK(r.mask == (std::uint64_t{7} << 6));
    CHECK(r.kind == FaultClass::stuck);
    CHECK(r.isolate_k - onset < static_cast<long>(0.1 * kRate));
  }
  SECTION("a unit whose axes all jump is isolated as a unit, not axis by axis") {
    UnitArrayMonitor m(coaligned(4), unit_of(4), kRate, settings());
    const RunResult r = run(m, rows, [&](long k, std::vector<double>& row) {
      if (k >= onset)
        for (int a = 0; a < 3; ++a) row[static_cast<std::size_t>(3 + a)] += 20.0;
    });
    REQUIRE(r.isolate_k >= onset);
    CHECK(r.mask == (std::uint64_t{7} << 3));
  }
}

TEST_CASE("UnitArrayMonitor: a minute of healthy data with time offsets raises no alarm", "[unit_array]") {
  const Synthetic syn;
  UnitArrayMonitor m(coaligned(4), unit_of(4), kRate, settings());
  CHECK(run(m, syn.rows(static_cast<long>(60 * kRate), 11), [](long, std::vector<double>&) {}).first_alarm < 0);
}

TEST_CASE("UnitArrayMonitor refuses arrays it cannot isolate in", "[unit_array]") {
  CHECK_THROWS_AS(UnitArrayMonitor(coaligned(2), unit_of(2), kRate, settings()), std::invalid_argument);
  CHECK_NOTHROW(UnitArrayMonitor(coaligned(3), unit_of(3), kRate, settings()));
}

TEST_CASE("Groups of 3-axis units in config: channels, rotations, isolability", "[unit_array][config]") {
  const std::string sensor = "{name: mems, bias_initial_sigma_deg_s: 1, noise_sigma_deg_s: 0.1, bias_rw_sigma_deg_s: 0, range_deg_s: 2000}";
  auto group = [&](const std::string& units, const std::string& extra = "") {
    return "group:\n  name: g\n  sample_rate_hz: 120\n" + extra + "  units:\n" + units;
  };
  const std::string unit = "    - {name: NAME, model: " + sensor + "}\n";
  auto units_named = [&](std::initializer_list<const char*> names) {
    std::string s;
    for (const char* n : names) {
      std::string u = unit;
      u.replace(u.find("NAME"), 4, n);
      s += u;
    }
    return s;
  };
  SECTION("four co-aligned units are a valid, isolable group of 12 channels") {
    const GroupModel g = config::parse_group(group(units_named({"a", "b", "c", "d"})), "g.yaml");
    REQUIRE(g.h.rows() == 12);
    CHECK(g.units.size() == 4);
    CHECK(g.units[2].first_channel == 6);
    CHECK(g.channel_unit[7] == 2);
    CHECK(g.channel_axis[7] == 1);
    CHECK(channel_name(g, 7) == "unit c y");
    CHECK_NOTHROW(validate_group(g));
  }
  SECTION("two co-aligned units detect but cannot isolate: refused, naming the channels and the line") {
    try {
      config::parse_group(group(units_named({"a", "b"})), "g.yaml");
      FAIL("accepted");
    } catch (const config::ConfigError& e) {
      CHECK(e.line() == 5);  // the units list
      CHECK(std::string(e.what()).find("unit a x and unit b x") != std::string::npos);
    }
  }
  SECTION("a unit's rotation maps its axes into the body frame") {
    const GroupModel g = config::parse_group(
        group("    - {name: a, model: " + sensor + ", rotation_deg: [0, 0, 90]}\n" + units_named({"b", "c"})), "g.yaml");
    CHECK(g.h(0, 1) == Approx(1.0));  // unit a's x axis is the body y axis
    CHECK(g.h(1, 0) == Approx(-1.0));
  }
  SECTION("a mixed group: single-axis sensors and units") {
    // two units alone cannot isolate (see above); two single-axis sensors, one on z and one
    // skewed, make every channel's fault distinguishable
    const std::string extra = "  geometry: {rows: [[0, 0, 1], [0.57735027, 0.57735027, 0.57735027]]}\n  sensors: {model: " + sensor + "}\n";
    const GroupModel g = config::parse_group(group(units_named({"a", "b"}), extra), "g.yaml");
    CHECK(g.h.rows() == 8);
    CHECK(g.single_axis_count() == 2);
    CHECK(g.channel_unit[0] == -1);
    CHECK(g.units[0].first_channel == 2);
    CHECK(channel_name(g, 0) == "sensor 1");
  }
  SECTION("bad unit entries are named with their line") {
    CHECK_THROWS_WITH(config::parse_group(group(units_named({"a", "a", "b"})), "g.yaml"), Catch::Contains("duplicate unit name 'a'"));
    CHECK_THROWS_WITH(config::parse_group(group("    - {name: a}\n" + units_named({"b", "c"})), "g.yaml"),
                      Catch::Contains("g.yaml:5") && Catch::Contains("give 'model'"));
    CHECK_THROWS_WITH(
        config::parse_group(group("    - {name: a, model: " + sensor + ", body_from_unit: [[1, 0, 0], [0, 1, 0], [0, 1, 0]]}\n" +
                                  units_named({"b", "c"})),
                            "g.yaml"),
        Catch::Contains("not a rotation matrix"));
    CHECK_THROWS_WITH(config::parse_group(group(units_named({"a", "b", "c"}), "  helper: {count: 1, axis: [1, 0, 0], model: " + sensor + "}\n"), "g.yaml"),
                      Catch::Contains("helper"));
  }
}

TEST_CASE("The pipeline commits every channel of a unit a strategy isolates together", "[unit_array]") {
  // A strategy that isolates unit 1 (channels 3-5) on epoch 5 and reports its own estimate.
  struct UnitStrategy : IsolationStrategy {
    std::string n = "unit_strategy";
    bool evaluate(const IsolationEpoch& e, IsolationOutput& out, std::string&) override {
      out.fault_detected = e.k == 5;
      if (e.k == 5) {
        out.isolated = 3;
        out.isolated_mask = std::uint64_t{7} << 3;
      }
      out.has_estimate = true;
      out.estimate = Eigen::Vector3d(1, 2, 3);
      return true;
    }
    void reset() override {}
    const std::string& name() const override { return n; }
    bool owns_detection() const override { return true; }
  };
  const GroupModel g = four_units();
  FdiPipeline p(g, std::make_unique<UnitStrategy>());
  std::vector<double> raw(12, 0.0);
  for (long k = 0; k < 5; ++k) p.step(k, raw.data(), nullptr);
  const PipelineOutput& out = p.step(5, raw.data(), nullptr);
  CHECK(out.isolated == std::vector<int>{3, 4, 5});
  CHECK(out.usable_mains == 9);
  CHECK(out.estimate_deg_s.isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST_CASE("A unit group left with channels that do not span 3 dimensions is not ready, and does not throw", "[unit_array]") {
  // four units; only unit 1 and unit 2's x arrive, then unit 1's x drops too: y, z, x' leave
  // every left-out group of the detector short of a dimension, and then the estimate itself
  const GroupModel g = four_units();
  FdiPipeline p(g, nullptr);
  std::vector<double> raw(12, 1.0);
  std::vector<std::uint8_t> all(12, 1), four(12, 0), two_axes(12, 0);
  for (int c = 0; c < 4; ++c) four[static_cast<std::size_t>(c)] = 1;
  two_axes[1] = two_axes[2] = 1;
  for (long k = 0; k < 5; ++k) p.step(k, raw.data(), nullptr, all.data());
  REQUIRE(p.output().ready);
  const PipelineOutput* out = nullptr;
  REQUIRE_NOTHROW(out = &p.step(5, raw.data(), nullptr, four.data()));
  CHECK(out->ready);
  CHECK_FALSE(out->can_detect);  // without channel 0, channels 1-3 are y, z, x: fine; without 1, x, z, x: not
  REQUIRE_NOTHROW(out = &p.step(6, raw.data(), nullptr, two_axes.data()));
  CHECK_FALSE(out->ready);
}

TEST_CASE("imu_array on a real flight: silent when healthy, a 10 deg/s step isolated within 1 s", "[unit_array][real]") {
  // path_12 of data/quadrotor-mimu (18.5 s, time offsets of about 1 sample between units),
  // through the plugin exactly as the service loads it
  const GroupModel g = config::load_group(FDI_SOURCE_DIR "/configs/groups/quadrotor_mimu.yaml");
  const auto format = recording::load_recording_format(FDI_SOURCE_DIR "/configs/recordings/quadrotor_mimu_paths.yaml");
  const Recording rec = recording::load_recording(format, FDI_SOURCE_DIR "/data/quadrotor-mimu/horizontal/path_12");
  const StrategyFactory make = make_strategy_factory(g);
  RecordingTrialOptions opt;
  opt.capture_calibration = true;
  SECTION("as recorded: no alarm, no isolation, and a calibration report with every unit's time offset") {
    const RecordingOutcome o = run_recording_trial(g, rec, make(), std::nullopt, 1, opt);
    CHECK(o.alarms == 0);
    CHECK(o.isolations == 0);
    REQUIRE(o.has_calibration);
    int offsets = 0;
    for (const auto& e : o.calibration.entries) offsets += e.name == "time_offset_s";
    CHECK(offsets == 4);
  }
  SECTION("a 10 deg/s step on imu2 y at 10 s: that channel, within 1 s") {
    RecordingFault f;
    f.spec.type = FaultType::step;
    f.spec.magnitude_deg_s = 10.0;
    f.spec.onset_s = 10.0;
    f.unit = 1;
    f.axis = 1;
    const RecordingOutcome o = run_recording_trial(g, rec, make(), f, 1, opt);
    CHECK(o.correct);
    CHECK(o.first_isolated == std::vector<int>{4});
    CHECK(static_cast<double>(o.isolate_k - o.onset_k + 1) / rec.sample_rate_hz < 1.0);
  }
}

TEST_CASE("imu_array needs its time alignment on flights whose units are offset", "[unit_array][real]") {
  // path_16: units offset by 2-4 samples (8-33 ms) from each other
  GroupModel g = config::load_group(FDI_SOURCE_DIR "/configs/groups/quadrotor_mimu.yaml");
  const auto format = recording::load_recording_format(FDI_SOURCE_DIR "/configs/recordings/quadrotor_mimu_paths.yaml");
  const Recording rec = recording::load_recording(format, FDI_SOURCE_DIR "/data/quadrotor-mimu/horizontal/path_16");
  CHECK(run_recording_trial(g, rec, make_strategy_factory(g)(), std::nullopt, 1).alarms == 0);
  g.isolation.set("max_time_offset_s", "0");  // no offset searched: the units compared as recorded
  CHECK(run_recording_trial(g, rec, make_strategy_factory(g)(), std::nullopt, 1).alarms > 0);
}

TEST_CASE("imu_array on a real flight's accelerometers: silent when healthy, a 2 m/s^2 step isolated within 1 s",
          "[unit_array][real][accel]") {
  // path_17: the flight whose healthy accelerometers disagree most (integrated 0.615 m/s, against
  // the group's 1.2 m/s), read from the Acc columns through the plugin as the service loads it
  const GroupModel g = config::load_group(FDI_SOURCE_DIR "/configs/groups/quadrotor_mimu_accel.yaml");
  REQUIRE(config::quantity_of(g) == config::Quantity::specific_force);
  const auto format = recording::load_recording_format(FDI_SOURCE_DIR "/configs/recordings/quadrotor_mimu_paths.yaml");
  const Recording rec = recording::load_recording(format, FDI_SOURCE_DIR "/data/quadrotor-mimu/horizontal/path_17",
                                                  config::Quantity::specific_force);
  REQUIRE(rec.unit == "m_s2");
  RecordingTrialOptions opt;
  opt.capture_calibration = true;
  SECTION("as recorded: no alarm, no isolation; the calibration report is in m/s^2 and m/s") {
    const RecordingOutcome o = run_recording_trial(g, rec, make_strategy_factory(g)(), std::nullopt, 1, opt);
    CHECK(o.alarms == 0);
    CHECK(o.isolations == 0);
    REQUIRE(o.has_calibration);
    int biases = 0, thresholds = 0;
    for (const auto& e : o.calibration.entries) {
      biases += e.name == "bias_m_s2";
      if (e.name == "threshold_m_s_1000ms") {
        ++thresholds;
        CHECK(e.value == Approx(1.2));  // the floor binds: the vibration's part is below it
      }
      CHECK(e.name.find("deg") == std::string::npos);
    }
    CHECK(biases == 12);
    CHECK(thresholds == 1);
  }
  SECTION("half the tolerance false-alarms on it: the threshold is what keeps it silent") {
    GroupModel tight = g;
    tight.isolation.set("velocity_tolerance_m_s", "0.5");
    CHECK(run_recording_trial(tight, rec, make_strategy_factory(tight)(), std::nullopt, 1).alarms > 0);
  }
  SECTION("a 2 m/s^2 step on imu3 z at 20 s: that channel, within 1 s") {
    RecordingFault f;
    f.spec.type = FaultType::step;
    f.spec.magnitude_deg_s = 2.0;  // in the group's unit: m/s^2
    f.spec.onset_s = 20.0;
    f.unit = 2;
    f.axis = 2;
    const RecordingOutcome o = run_recording_trial(g, rec, make_strategy_factory(g)(), f, 1, opt);
    CHECK(o.correct);
    CHECK(o.first_isolated == std::vector<int>{8});
    CHECK(static_cast<double>(o.isolate_k - o.onset_k + 1) / rec.sample_rate_hz < 1.0);
  }
  SECTION("a group and a recording of different quantities do not replay") {
    const GroupModel gyro = config::load_group(FDI_SOURCE_DIR "/configs/groups/quadrotor_mimu.yaml");
    CHECK_THROWS_WITH(check_recording_fits(gyro, rec), Catch::Matchers::Contains("holds specific force (m/s^2)"));
    const Recording rates = recording::load_recording(format, FDI_SOURCE_DIR "/data/quadrotor-mimu/horizontal/path_12");
    CHECK_THROWS_WITH(check_recording_fits(g, rates), Catch::Matchers::Contains("holds angular rate (deg/s)"));
  }
  SECTION("the gyro spelling of the tolerance is refused for accelerometers") {
    GroupModel wrong = g;
    wrong.isolation.params.erase(std::remove_if(wrong.isolation.params.begin(), wrong.isolation.params.end(),
                                                [](const auto& kv) { return kv.first == "velocity_tolerance_m_s"; }),
                                 wrong.isolation.params.end());
    wrong.isolation.set("angle_tolerance_deg", "6");
    CHECK_THROWS_WITH(make_strategy_factory(wrong)(), Catch::Matchers::Contains("give velocity_tolerance_m_s"));
  }
}
