// The scenario schema's 3-axis unit parts: a group replaying a recording (its units mapped to
// the group's in order), the wire mode, and faults named by unit and axis.
#include <catch2/catch.hpp>

#include <string>

#include "scenario_config.hpp"

using namespace fdi;
using namespace fdi::config;

namespace {

const std::string kDir = std::string(FDI_SOURCE_DIR) + "/configs/scenarios";

/// A scenario with one group of the quadrotor's four units; `extra` goes under the group entry.
std::string flight(const std::string& extra) {
  return "scenario:\n"
         "  name: t\n"
         "  duration_s: 20\n"
         "  groups:\n"
         "    - id: imu\n"
         "      config: ../groups/quadrotor_mimu.yaml\n" +
         extra;
}

const std::string kRecording =
    "      recording: {format: ../recordings/quadrotor_mimu_paths.yaml, path: ../../data/quadrotor-mimu/horizontal/path_12}\n";

}  // namespace

TEST_CASE("a scenario group replays a recording of its units, published per unit unless told", "[config][scenario]") {
  const ScenarioConfig s = parse_scenario(flight(kRecording), "t.yaml", kDir);
  const ScenarioGroup& g = s.groups[0];
  REQUIRE(g.recording.has_value());
  CHECK(g.recording->format.name == "quadrotor_mimu_paths");
  CHECK(g.recording->format.units.size() == 4);
  CHECK(g.recording->path == std::string(FDI_SOURCE_DIR) + "/data/quadrotor-mimu/horizontal/path_12");
  CHECK(g.recording->source == "t.yaml:7");
  CHECK(g.wire == WireMode::unit);
  CHECK(parse_scenario(flight(kRecording + "      wire: channel\n"), "t.yaml", kDir).groups[0].wire == WireMode::channel);
  // a simulated group of units goes per channel unless told
  CHECK(parse_scenario(flight(""), "t.yaml", kDir).groups[0].wire == WireMode::channel);
  CHECK(parse_scenario(flight("      wire: unit\n"), "t.yaml", kDir).groups[0].wire == WireMode::unit);
}

TEST_CASE("a recording that does not fit its group is a config error naming file and line", "[config][scenario]") {
  // the raw DOT session's format also has four units (dot1..dot7): it fits by count
  CHECK_NOTHROW(parse_scenario(
      flight("      recording: {format: ../recordings/xsens_dot_raw.yaml, path: ../../data/quadrotor-mimu/raw}\n"), "t.yaml", kDir));
  // three units for four
  CHECK_THROWS_WITH(parse_scenario(flight("      recording:\n"
                                          "        format: {name: three, sample_rate_hz: 120, match: row, rate_unit: deg_s, units: [\n"
                                          "          {name: a, file: a.csv, columns: [x, y, z]},\n"
                                          "          {name: b, file: b.csv, columns: [x, y, z]},\n"
                                          "          {name: c, file: c.csv, columns: [x, y, z]}]}\n"
                                          "        path: ../../data/quadrotor-mimu/horizontal/path_12\n"),
                                   "t.yaml", kDir),
                    Catch::StartsWith("t.yaml:8: key 'scenario.groups[0].recording': the recording format 'three' has 3 unit(s) "
                                      "(a, b, c) but the group 4 (imu1, imu2, imu3, imu4)"));
  CHECK_THROWS_WITH(parse_scenario(flight("      recording: {format: ../recordings/quadrotor_mimu_paths.yaml, path: nowhere}\n"),
                                   "t.yaml", kDir),
                    Catch::StartsWith("t.yaml:7: key 'scenario.groups[0].recording.path': recording 'nowhere' not found"));
  CHECK_THROWS_WITH(parse_scenario(flight(kRecording + "      trajectory: {constant_deg_s: [0, 0, 1]}\n"), "t.yaml", kDir),
                    Catch::StartsWith("t.yaml:8: key 'scenario.groups[0].trajectory': a group that replays a recording has no trajectory"));
  // a group without units
  CHECK_THROWS_WITH(parse_scenario("scenario:\n  name: t\n  duration_s: 20\n  groups:\n    - id: g\n"
                                   "      config: ../groups/four_main.yaml\n" + kRecording,
                                   "t.yaml", kDir),
                    Catch::Contains("t.yaml:7: key 'scenario.groups[0].recording': the group has no 3-axis units"));
  CHECK_THROWS_WITH(parse_scenario("scenario:\n  name: t\n  duration_s: 20\n  groups:\n    - id: g\n"
                                   "      config: ../groups/four_main.yaml\n      wire: unit\n",
                                   "t.yaml", kDir),
                    "t.yaml:7: key 'scenario.groups[0].wire': wire: unit needs a group with 3-axis units");
}

TEST_CASE("a fault names its channel, or a unit and axis, or a whole unit", "[config][scenario]") {
  const ScenarioConfig s = parse_scenario(flight(kRecording +
                                                 "      faults:\n"
                                                 "        - {type: step, unit: imu2, axis: y, onset_s: 12, magnitude_deg_s: 10}\n"
                                                 "        - {type: ramp, unit: 4, axis: z, onset_s: 3, slope_deg_s2: 0.5}\n"
                                                 "        - type: stuck\n"
                                                 "          unit: imu3\n"
                                                 "          onset_s: 5\n"
                                                 "        - {type: step, channel: 2, onset_s: 1, magnitude_deg_s: 1}\n"),
                                          "t.yaml", kDir);
  const auto& f = s.groups[0].faults;
  REQUIRE(f.size() == 6);
  CHECK(f[0].channel == 4);  // imu2 y: channels 3, 4, 5
  CHECK(f[0].type == FaultType::step);
  CHECK(f[0].onset_s == 12.0);
  CHECK(f[0].magnitude_deg_s == 10.0);
  CHECK(f[1].channel == 11);  // unit 4 (1-based), z
  CHECK(f[1].slope_deg_s2 == 0.5);
  for (int a = 0; a < 3; ++a) {  // imu3, all three axes
    CHECK(f[static_cast<std::size_t>(2 + a)].channel == 6 + a);
    CHECK(f[static_cast<std::size_t>(2 + a)].type == FaultType::stuck);
    CHECK(f[static_cast<std::size_t>(2 + a)].onset_s == 5.0);
  }
  CHECK(f[5].channel == 1);

  auto error = [&](const std::string& entry) {
    try {
      parse_scenario(flight(kRecording + "      faults:\n        - " + entry + "\n"), "t.yaml", kDir);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(error("{type: step, unit: imu9, axis: y, onset_s: 1, magnitude_deg_s: 1}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].unit': unknown unit 'imu9' (expected one of: imu1, imu2, imu3, imu4, or 1..4)");
  CHECK(error("{type: step, unit: 5, onset_s: 1, magnitude_deg_s: 1}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].unit': unknown unit '5' (expected one of: imu1, imu2, imu3, imu4, or 1..4)");
  CHECK(error("{type: step, unit: imu1, axis: w, onset_s: 1, magnitude_deg_s: 1}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].axis': unknown axis 'w' (expected x, y or z)");
  CHECK(error("{type: step, axis: x, channel: 1, onset_s: 1, magnitude_deg_s: 1}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].axis': 'axis' goes with 'unit' (or give the channel)");
  CHECK(error("{type: step, unit: imu1, channel: 1, onset_s: 1, magnitude_deg_s: 1}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].channel': give either channel or unit (and axis), not both");
  // the fault schema's own checks, on an entry named by unit: same file, line and key
  CHECK(error("{type: step, unit: imu1, axis: x, onset_s: 30, magnitude_deg_s: 1}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].onset_s': the onset must come before the end of the scenario (duration_s)");
  CHECK(error("{type: step, unit: imu1, axis: x, onset_s: 1, magnitude: 1}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].magnitude': unknown key (expected one of: channel, duration_s, "
        "magnitude_deg_s, magnitude_m_s2, onset_s, type)");
  CHECK(error("{type: ramp, unit: imu1, axis: x, onset_s: 1, slope_deg_s2: [1, 2]}") ==
        "t.yaml:9: key 'scenario.groups[0].faults[0].slope_deg_s2': expected a number or a text value");
  CHECK_THROWS_WITH(parse_scenario(flight(kRecording + "      faults:\n"
                                                       "        - type: step\n"
                                                       "          unit: imu1\n"
                                                       "          axis: x\n"
                                                       "          onset_s: 1\n"
                                                       "          magnitude_deg_s: fast\n"),
                                   "t.yaml", kDir),
                    "t.yaml:13: key 'scenario.groups[0].faults[0].magnitude_deg_s': expected a number, got 'fast'");
}

TEST_CASE("an unknown_unit bad sample goes with unit samples", "[config][scenario]") {
  const ScenarioConfig s =
      parse_scenario(flight(kRecording + "      bad_samples: [{kind: unknown_unit, epoch: 10}, {kind: nan, epoch: 11, channel: 5}]\n"),
                     "t.yaml", kDir);
  REQUIRE(s.groups[0].bad_samples.size() == 2);
  CHECK(s.groups[0].bad_samples[0].kind == BadSampleSpec::Kind::unknown_unit);
  CHECK(s.groups[0].bad_samples[1].channel == 4);
  CHECK_THROWS_WITH(parse_scenario(flight("      bad_samples: [{kind: unknown_unit, epoch: 10}]\n"), "t.yaml", kDir),
                    Catch::StartsWith("t.yaml:7: key 'scenario.groups[0].bad_samples[0].kind': an unknown_unit sample goes with wire: unit"));
}
