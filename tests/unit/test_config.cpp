#include <catch2/catch.hpp>
#include <string>

#include "experiment_config.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/service/service_config.hpp"
#include "scenario_config.hpp"
#include "validate_config.hpp"
#include "fdi/model/units.hpp"

using namespace fdi;
using namespace fdi::config;
using Catch::Matchers::Contains;

namespace {
const std::string kSensors = std::string(FDI_SOURCE_DIR) + "/configs/sensors";

std::string group_yaml(const std::string& geometry = "    preset: tetrahedral\n",
                       const std::string& extra = "") {
  return "group:\n"
         "  name: g\n"
         "  sample_rate_hz: 100\n"
         "  geometry:\n" +
         geometry +
         "  sensors:\n"
         "    model: main_eg1300.yaml\n" +
         extra;
}

/// Runs f, which must throw ConfigError, and returns it.
template <class F>
ConfigError config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError was thrown");
  return ConfigError("", 0, "", "");
}
}  // namespace

TEST_CASE("the project's configs load with the thesis's parameters", "[config]") {
  const std::string dir = std::string(FDI_SOURCE_DIR) + "/configs";
  const SensorSpec main = load_sensor_model(dir + "/sensors/main_eg1300.yaml");
  CHECK(main.noise_sigma_deg_s == Approx(units::deg_h_to_deg_s(0.01)));
  CHECK(main.bias_rw_sigma_deg_s == Approx(units::deg_h_to_deg_s(0.001)));
  CHECK(main.range_deg_s == 343.0);
  const SensorSpec cl = load_sensor_model(dir + "/sensors/cluster_crs07.yaml");
  CHECK(cl.noise_sigma_deg_s == Approx(0.05));  // given in deg/s
  CHECK(cl.bias_initial_sigma_deg_s == Approx(100.0 / 3600.0));
  const GroupModel four = load_group(dir + "/groups/four_main.yaml");
  CHECK(four.h.rows() == 4);
  CHECK(four.sensors.size() == 4);
  CHECK(four.filters.median_window == 3);
  CHECK(four.filters.wma_half_width == 2);
  CHECK(four.tau_deg_s == Approx(4e-5));
  const GroupModel five = load_group(dir + "/groups/five_main.yaml");
  CHECK(five.h.rows() == 5);
  const ExperimentConfig e = load_experiment(dir + "/experiments/four_main_step_detection.yaml");
  CHECK(e.protocol == Protocol::detection);
  REQUIRE(e.fault.has_value());
  CHECK(e.fault->channel == 0);  // 1-based in the file
  CHECK(e.sweep_parameter == "magnitude_deg_s");
  CHECK(e.sweep_values.size() == 6);
  CHECK(validate_file(dir + "/groups/five_main.yaml") == FileKind::group);
}

TEST_CASE("a group can use explicit rows and per-channel sensor models", "[config]") {
  const std::string yaml =
      "group:\n  name: mixed\n  geometry:\n    rows: [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.5773502691896258, 0.5773502691896258, 0.5773502691896258]]\n"
      "  sensors:\n    - model: main_eg1300.yaml\n    - model: main_eg1300.yaml\n    - model: main_eg1300.yaml\n"
      "    - model: {name: inline, bias_initial_sigma_deg_h: 1, noise_sigma_deg_s: 0.001, bias_rw_sigma_deg_h: 0, range_deg_s: 100}\n";
  const GroupModel g = parse_group(yaml, "mixed.yaml", kSensors);
  CHECK(g.sensors[3].name == "inline");
  CHECK(g.sensors[3].noise_sigma_deg_s == Approx(0.001));
  CHECK(g.sample_rate_hz == 100.0);  // default
}

// At least ten distinct kinds of malformed input, each with file, line and key.
TEST_CASE("malformed configs give one clear error naming file, line and key", "[config]") {
  SECTION("malformed YAML") {
    const auto e = config_error([] { parse_group("group:\n  name: [unclosed\n", "bad.yaml", kSensors); });
    CHECK(e.file() == "bad.yaml");
    CHECK(e.line() >= 2);
    CHECK_THAT(e.what(), Contains("malformed YAML"));
  }
  SECTION("unknown key") {
    const auto e = config_error([] { parse_group(group_yaml("    preset: tetrahedral\n", "  colour: blue\n"), "g.yaml", kSensors); });
    CHECK(e.key() == "group.colour");
    CHECK(e.line() == 8);
    CHECK_THAT(e.what(), Contains("g.yaml:8: key 'group.colour': unknown key"));
  }
  SECTION("wrong type") {
    const auto e = config_error([] {
      parse_group(group_yaml("    preset: tetrahedral\n", "  detection:\n    tau_deg_s: small\n"), "g.yaml", kSensors);
    });
    CHECK(e.key() == "group.detection.tau_deg_s");
    CHECK(e.line() == 9);
    CHECK_THAT(e.what(), Contains("expected a number"));
  }
  SECTION("missing field") {
    const auto e = config_error([] { parse_group("group:\n  name: g\n  geometry: {preset: tetrahedral}\n", "g.yaml", kSensors); });
    CHECK(e.key() == "group.sensors");
    CHECK(e.line() == 2);
    CHECK_THAT(e.what(), Contains("missing required key"));
  }
  SECTION("negative sigma") {
    const auto e = config_error([] {
      parse_sensor_model("sensor_model:\n  name: s\n  bias_initial_sigma_deg_h: 0.01\n  noise_sigma_deg_h: -0.01\n"
                         "  bias_rw_sigma_deg_h: 0\n  range_deg_s: 100\n",
                         "s.yaml");
    });
    CHECK(e.key() == "sensor_model.noise_sigma_deg_h");
    CHECK(e.line() == 4);
    CHECK_THAT(e.what(), Contains(">= 0"));
  }
  SECTION("coplanar axes name the sensors") {
    const auto e = config_error([] {
      parse_group(group_yaml("    rows: [[0, 0, -1], [0.4714045207910317, 0.816496580927726, 0.3333333333333333], "
                             "[1, 0, 0], [-0.9428090415820634, 0, 0.3333333333333333]]\n"),
                  "g.yaml", kSensors);
    });
    CHECK(e.key() == "group.geometry");
    CHECK(e.line() == 5);
    CHECK_THAT(e.what(), Contains("sensors 1, 3 and 4 are coplanar"));
  }
  SECTION("missing referenced file") {
    const auto e = config_error([] {
      parse_group("group:\n  name: g\n  geometry: {preset: tetrahedral}\n  sensors:\n    model: nowhere.yaml\n", "g.yaml", kSensors);
    });
    CHECK(e.key() == "group.sensors.model");
    CHECK(e.line() == 5);
    CHECK_THAT(e.what(), Contains("'nowhere.yaml' not found"));
  }
  SECTION("missing file") {
    const auto e = config_error([] { load_group("/nonexistent/dir/group.yaml"); });
    CHECK(e.file() == "/nonexistent/dir/group.yaml");
    CHECK_THAT(e.what(), Contains("cannot open file"));
  }
  SECTION("both unit variants of one quantity") {
    const auto e = config_error([] {
      parse_sensor_model("sensor_model:\n  name: s\n  bias_initial_sigma_deg_h: 0.01\n  noise_sigma_deg_h: 0.01\n"
                         "  noise_sigma_deg_s: 0.01\n  bias_rw_sigma_deg_h: 0\n  range_deg_s: 100\n",
                         "s.yaml");
    });
    CHECK_THAT(e.what(), Contains("give one of noise_sigma_deg_h, noise_sigma_deg_s or noise_sigma_m_s2"));
    CHECK(e.line() == 5);
  }
  SECTION("even median window") {
    const auto e = config_error([] {
      parse_group(group_yaml("    preset: tetrahedral\n", "  filters:\n    median_window: 4\n"), "g.yaml", kSensors);
    });
    CHECK(e.key() == "group.filters.median_window");
    CHECK_THAT(e.what(), Contains("odd"));
  }
  SECTION("unknown geometry preset") {
    const auto e = config_error([] { parse_group(group_yaml("    preset: octahedral\n"), "g.yaml", kSensors); });
    CHECK(e.key() == "group.geometry.preset");
    CHECK(e.line() == 5);
  }
  SECTION("duplicate key") {
    const auto e = config_error([] { parse_group(group_yaml("    preset: tetrahedral\n", "  name: again\n"), "g.yaml", kSensors); });
    CHECK(e.key() == "group.name");
    CHECK_THAT(e.what(), Contains("duplicate key"));
  }
  SECTION("fault channel out of range") {
    const auto e = config_error([] {
      parse_experiment("experiment:\n  name: e\n  group: ../groups/four_main.yaml\n  protocol: detection\n  duration_s: 60\n"
                       "  fault:\n    type: step\n    channel: 5\n    onset_s: 20\n    magnitude_deg_s: 1e-4\n",
                       "e.yaml", kSensors);
    });
    CHECK(e.key() == "experiment.fault.channel");
    CHECK(e.line() == 8);
  }
  SECTION("fault onset after the end of the run") {
    const auto e = config_error([] {
      parse_experiment("experiment:\n  name: e\n  group: ../groups/four_main.yaml\n  protocol: detection\n  duration_s: 10\n"
                       "  fault:\n    type: ramp\n    channel: 1\n    onset_s: 20\n    slope_deg_s2: 1e-4\n",
                       "e.yaml", kSensors);
    });
    CHECK(e.key() == "experiment.fault.onset_s");
  }
  SECTION("a parameter that does not belong to the fault type") {
    const auto e = config_error([] {
      parse_experiment("experiment:\n  name: e\n  group: ../groups/four_main.yaml\n  protocol: detection\n  duration_s: 60\n"
                       "  fault:\n    type: step\n    channel: 1\n    onset_s: 20\n    slope_deg_s2: 1e-4\n",
                       "e.yaml", kSensors);
    });
    CHECK(e.key() == "experiment.fault.slope_deg_s2");
    CHECK(e.line() == 10);
  }
  SECTION("a false-alarm experiment with a fault") {
    const auto e = config_error([] {
      parse_experiment("experiment:\n  name: e\n  group: ../groups/four_main.yaml\n  protocol: false_alarm\n  duration_s: 60\n"
                       "  fault:\n    type: step\n",
                       "e.yaml", kSensors);
    });
    CHECK(e.key() == "experiment.fault");
  }
  SECTION("a file of the wrong kind") {
    const auto e = config_error([] { parse_group("sensor_model:\n  name: x\n", "g.yaml", kSensors); });
    CHECK(e.line() == 1);
    CHECK_THAT(e.what(), Contains("must be a 'group' file"));
  }
}

TEST_CASE("the default service config runs gyros and accelerometers as two groups", "[config][service]") {
  const ServiceConfig s = load_service(std::string(FDI_SOURCE_DIR) + "/configs/service.yaml");
  REQUIRE(s.groups.size() == 2);
  CHECK(s.groups[0].id == "gyro");
  CHECK(s.groups[0].quantity == Quantity::angular_rate);
  CHECK(s.groups[0].group.isolation.plugin == "aux_sensor");
  CHECK(s.groups[1].id == "accel");
  CHECK(s.groups[1].quantity == Quantity::specific_force);
  CHECK(s.groups[1].group.sensors[0].unit == "m_s2");
  CHECK(s.groups[1].group.tau_deg_s == Approx(7.2e-3));
  CHECK(s.deadline_ms == 200);
  CHECK(s.alignment.stale_ns == 200'000'000);  // staleness follows the DDS deadline
  CHECK(s.alignment.timeout_ns == 50'000'000);
  CHECK(s.alignment.buffer_epochs == 64);
  CHECK(s.heartbeat_ms == 1000);
}

TEST_CASE("the demo scenario has the step in gyro sensor 2 and gravity on the accelerometers", "[config][service]") {
  const ScenarioConfig s = load_scenario(std::string(FDI_SOURCE_DIR) + "/configs/scenarios/step_fault_demo.yaml");
  REQUIRE(s.groups.size() == 2);
  REQUIRE(s.groups[0].faults.size() == 1);
  CHECK(s.groups[0].faults[0].channel == 1);  // sensor 2, 0-based
  CHECK(s.groups[0].faults[0].magnitude_deg_s == Approx(0.1));
  CHECK(s.groups[0].faults[0].onset_s == Approx(8.0));
  CHECK(s.groups[0].trajectory.kind == Trajectory::Kind::thesis_eq_4_1);
  CHECK(s.groups[1].trajectory.kind == Trajectory::Kind::constant);
  CHECK(s.groups[1].trajectory.constant_deg_s(2) == Approx(-9.80665));
  CHECK(s.effective_rate_hz() == Approx(100.0));
  CHECK(s.real_time);
}

TEST_CASE("scenario faults and bad samples parse, with accelerometer units accepted", "[config][service]") {
  const std::string dir = std::string(FDI_SOURCE_DIR) + "/configs/scenarios";
  const ScenarioConfig s = parse_scenario(R"(scenario:
  name: t
  duration_s: 10
  real_time: false
  groups:
    - id: accel
      quantity: specific_force
      config: ../groups/accel_aux_sensor.yaml
      faults:
        - {type: step, channel: 5, onset_s: 2, magnitude_m_s2: 0.5}
        - {type: ramp, channel: 1, onset_s: 3, slope_m_s3: 0.01}
      bad_samples:
        - {kind: old_epoch, epoch: 100, channel: 2}
)", "t.yaml", dir);
  const auto& g = s.groups[0];
  CHECK_FALSE(s.real_time);
  REQUIRE(g.faults.size() == 2);
  CHECK(g.faults[0].channel == 4);  // the aux accelerometer
  CHECK(g.faults[0].magnitude_deg_s == Approx(0.5));
  CHECK(g.faults[1].slope_deg_s2 == Approx(0.01));
  REQUIRE(g.bad_samples.size() == 1);
  CHECK(g.bad_samples[0].kind == BadSampleSpec::Kind::old_epoch);
  CHECK(g.bad_samples[0].channel == 1);
  CHECK_THROWS_WITH(parse_scenario(R"(scenario:
  name: t
  duration_s: 10
  groups:
    - id: gyro
      quantity: specific_force
      config: ../groups/four_main.yaml
)", "u.yaml", dir), Catch::Contains("u.yaml:7: key 'scenario.groups[0].config'") && Catch::Contains("not in m/s^2"));
}

TEST_CASE("the generic reader: typed getters, unknown keys, references, paths, plugin settings", "[config][reader]") {
  const Document doc = Document::parse(R"(thing:
  count: 7
  ratio: -0.5
  flag: no
  name: [not, text]
  where: sub/file.csv
  plugin_settings:
    plugin: x
    eps_deg_s: 0.1
    weights: [1, 2]
    nested: {a: 3}
)", "t.yaml", "/base/dir");
  const Node t = doc.top("thing");
  CHECK(t.key() == "thing");
  CHECK(t.at("count").integer(0, 10) == 7);
  CHECK_THROWS_WITH(t.at("count").integer(0, 5), "t.yaml:2: key 'thing.count': must be between 0 and 5");
  CHECK(t.at("ratio").number() == -0.5);
  CHECK_THROWS_WITH(t.at("ratio").non_negative(), "t.yaml:3: key 'thing.ratio': must be >= 0, got -0.5");
  CHECK_THROWS_WITH(t.at("ratio").positive(), "t.yaml:3: key 'thing.ratio': must be > 0, got -0.5");
  CHECK_FALSE(t.at("flag").boolean());
  CHECK_THROWS_WITH(t.at("count").boolean(), "t.yaml:2: key 'thing.count': expected true or false");
  CHECK_THROWS_WITH(t.at("name").text(), "t.yaml:5: key 'thing.name': expected a text value");
  CHECK_THROWS_WITH(t.at("missing"), "t.yaml:2: key 'thing.missing': missing required key");
  CHECK_FALSE(t.opt("missing").has_value());
  CHECK_THROWS_WITH(t.allow_only({"count", "ratio", "flag", "name", "plugin_settings"}),
                    "t.yaml:6: key 'thing.where': unknown key (expected one of: count, flag, name, plugin_settings, ratio)");
  CHECK(t.at("where").resolve(t.at("where").text()) == "/base/dir/sub/file.csv");
  CHECK(t.at("where").resolve("/abs/x.csv") == "/abs/x.csv");
  CHECK_THROWS_WITH(t.at("where").file_reference("log"),
                    "t.yaml:6: key 'thing.where': log file 'sub/file.csv' not found (looked for /base/dir/sub/file.csv)");
  CHECK_FALSE(t.at("plugin_settings").file_reference("log").has_value());  // inline mapping
  const auto flat = t.at("plugin_settings").flatten({"plugin"});
  REQUIRE(flat.size() == 4);
  CHECK(flat[0].key == "eps_deg_s");
  CHECK(flat[0].value == "0.1");
  CHECK(flat[0].source == "t.yaml:9");
  CHECK(flat[1].key == "weights[0]");
  CHECK(flat[2].key == "weights[1]");
  CHECK(flat[3].key == "nested.a");
  CHECK(flat[3].source == "t.yaml:11");
  const auto items = t.at("name").items();
  REQUIRE(items.size() == 2);
  CHECK(items[1].key() == "thing.name[1]");
  CHECK_THROWS_WITH(Document::parse("thing: 1\nother: 2\n", "two.yaml").top("thing"),
                    "two.yaml:1: a thing file holds exactly one top-level key 'thing'");
  CHECK_THROWS_WITH(Document::load("/nonexistent/x.yaml"), "/nonexistent/x.yaml: cannot open file (missing or unreadable)");
  // a group may be a file reference (resolved against the referring file) or inline
  const ExperimentConfig e = parse_experiment(
      "experiment:\n  name: e\n  group: ../groups/four_main.yaml\n  protocol: false_alarm\n  duration_s: 60\n", "e.yaml",
      std::string(FDI_SOURCE_DIR) + "/configs/experiments");
  CHECK(e.group.h.rows() == 4);
}

TEST_CASE("real-data experiments on accelerometers: faults in m/s^2, recordings with accelerometer columns", "[config][accel]") {
  const std::string dir = std::string(FDI_SOURCE_DIR) + "/configs";
  const ExperimentConfig e = load_experiment(dir + "/experiments/real_quadrotor_accel_step_isolation.yaml");
  CHECK(quantity_of(e.group) == Quantity::specific_force);
  CHECK(e.sweep_parameter == "magnitude_m_s2");
  REQUIRE(e.recording_fault.has_value());
  CHECK(e.recording_fault->spec.magnitude_deg_s == Approx(e.sweep_values.front()));  // the field holds the group's unit
  for (const auto& r : e.recordings) CHECK(r.format.has_specific_force());
  FaultSpec f;
  CHECK(set_fault_parameter(f, "magnitude_m_s2", 0.7));
  CHECK(f.magnitude_deg_s == 0.7);
  CHECK(set_fault_parameter(f, "slope_m_s3", 0.2));
  CHECK(f.slope_deg_s2 == 0.2);
  CHECK_FALSE(set_fault_parameter(f, "magnitude_m_s", 1.0));
  CHECK(accel_key("magnitude_deg_s") == "magnitude_m_s2");
  CHECK(accel_key("frequency_hz").empty());
  CHECK(quantity_of(load_group(dir + "/groups/quadrotor_mimu.yaml")) == Quantity::angular_rate);
  CHECK(validate_file(dir + "/experiments/real_quadrotor_accel_false_alarm.yaml") == FileKind::experiment);
}
