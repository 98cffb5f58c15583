// Operator commands and restored isolations in the service's engine (no DDS): CLEAR_ISOLATION,
// RECALIBRATE, SWITCH_STRATEGY and their refusals; isolations handed out for persistence.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "fdi/service/engine.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/service/service_config.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/simulation/sensor_model.hpp"

using namespace fdi;
using fdi::service::CommandRequest;
using fdi::service::Engine;
using fdi::service::EngineOutput;
using fdi::service::Event;
using fdi::service::IngestCounters;

namespace {

constexpr std::int64_t ms = 1'000'000;
const Eigen::Vector3d kTruth(0.5, -0.25, 1.0);  // deg/s

std::string groups_dir() { return std::string(FDI_SOURCE_DIR) + "/configs/groups/"; }
GroupModel group(const std::string& name) { return config::load_group(groups_dir() + name + ".yaml"); }

config::ServiceConfig service_config(const std::string& group_name) {
  config::ServiceConfig cfg;
  cfg.alignment.buffer_epochs = 16;
  cfg.alignment.timeout_ns = 50 * ms;
  cfg.alignment.stale_ns = 200 * ms;
  config::ServiceGroup g;
  g.id = "gyro";
  g.group = group(group_name);
  cfg.groups.push_back(g);
  return cfg;
}

/// An engine running one group from a simulated source (mains + helpers) at 100 Hz; a 0.1 deg/s
/// step on `fault_channel` from `onset_s` (none: -1).
struct Fixture {
  explicit Fixture(const std::string& group_name, int fault_channel = -1, double onset_s = 3.0)
      : cfg(service_config(group_name)),
        engine(cfg),
        g(cfg.groups[0].group),
        mains(g.h, g.sensors, g.dt_s(), 21),
        helpers(make_helper_array(g, g.dt_s(), 22)),
        n(static_cast<int>(g.h.rows()) + g.helper_count),
        values(static_cast<std::size_t>(n)) {
    if (fault_channel >= 0) {
      FaultSpec f;
      f.channel = fault_channel;
      f.onset_s = onset_s;
      f.magnitude_deg_s = 0.1;
      mains.add_fault(f, 21);
    }
  }
  void epochs(int count) {
    for (int i = 0; i < count; ++i, ++k) {
      mains.sample(k, kTruth, values.data());
      helpers.sample(k, kTruth, values.data() + g.h.rows());
      for (int c = 0; c < n; ++c) {
        Event e;
        e.group = 0;
        e.channel = c;
        e.epoch = static_cast<std::uint64_t>(k);
        e.value = values[static_cast<std::size_t>(c)];
        e.timestamp_ns = t;
        e.arrival_ns = t;
        engine.consume(e);
      }
      out.clear();
      engine.step(t, counters, out);
      for (const auto& iso : out.isolations) handed_out.push_back(iso.isolated);
      if (!out.recovered.empty()) last_mask = out.recovered.back().estimate.used_mask;
      t += 10 * ms;
    }
  }
  const GroupHealth& health() const { return engine.monitor(0).last_health(); }
  service::CommandOutcome run(CommandRequest r) {
    r.group = r.group.empty() ? "gyro" : r.group;
    EngineOutput o;
    auto res = engine.execute(r, o);
    for (const auto& iso : o.isolations) handed_out.push_back(iso.isolated);
    return res;
  }
  bool logged(const std::string& part) const {
    for (const auto& l : out.logs)
      if (l.text.find(part) != std::string::npos) return true;
    return false;
  }

  config::ServiceConfig cfg;
  Engine engine;
  GroupModel g;
  SensorArray mains, helpers;
  int n;
  std::vector<double> values;
  IngestCounters counters;
  EngineOutput out;
  std::vector<std::vector<int>> handed_out;
  std::uint64_t last_mask = 0;
  std::int64_t t = 5000 * ms;
  long k = 0;
};

CommandRequest clear(int channel) {
  CommandRequest r;
  r.kind = CommandRequest::Kind::clear_isolation;
  r.channel = channel;
  return r;
}

CommandRequest switch_to(const std::string& file) {
  CommandRequest r;
  r.kind = CommandRequest::Kind::switch_strategy;
  r.switch_file = file;
  r.switch_to = config::load_group(file);
  return r;
}

/// A copy of a group file in `dir` with `from` replaced by `to` (paths inside made absolute).
std::string edited_group(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(groups_dir() + name + ".yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string rel = "../sensors/", abs = std::string(FDI_SOURCE_DIR) + "/configs/sensors/";
  for (auto p = text.find(rel); p != std::string::npos; p = text.find(rel, p + abs.size())) text.replace(p, rel.size(), abs);
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  const std::string path = (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + std::string("/fdi-cmd-") + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

}  // namespace

SCENARIO("a step isolated, then cleared by the operator", "[service][commands]") {
  GIVEN("aux_sensor with a step on channel 2 at 3 s") {
    Fixture f("aux_sensor", 2, 3.0);
    f.epochs(500);
    REQUIRE(f.health().state == GroupState::isolated);
    REQUIRE(f.health().isolated_channels == std::vector<int>{2});
    REQUIRE(f.handed_out == std::vector<std::vector<int>>{{2}});  // persisted once, at the isolation
    THEN("refusals: a channel out of range, one not isolated, an unknown group") {
      CHECK_THAT(f.run(clear(7)).reason, Catch::Contains("channel_id 7 is out of range"));
      CHECK_THAT(f.run(clear(1)).reason, Catch::Contains("channel_id 1 is not isolated"));
      CommandRequest r = clear(-1);
      r.group = "accel";
      CHECK_THAT(f.run(r).reason, Catch::Contains("unknown group 'accel'"));
      CHECK(f.health().isolated_channels == std::vector<int>{2});
    }
    WHEN("the operator clears it (the sensor was replaced: the fault is gone)") {
      f.mains = SensorArray(f.g.h, f.g.sensors, f.g.dt_s(), 31);  // a healthy assembly
      const auto res = f.run(clear(2));
      THEN("it is released, handed out for persistence, and the group is NOMINAL once warm") {
        CHECK(res.accepted);
        CHECK_THAT(res.reason, Catch::Contains("released sensor 3 (channel_id 2)") && Catch::Contains("aux_sensor re-created"));
        CHECK(f.handed_out.back().empty());
        f.epochs(20);
        CHECK(f.health().state == GroupState::nominal);
        CHECK(f.health().isolated_channels.empty());
        CHECK(f.last_mask == 0xF);
        CHECK_FALSE(f.logged("isolated sensor"));
        AND_THEN("a second clear is refused: nothing is isolated") {
          const auto again = f.run(clear(-1));
          CHECK_FALSE(again.accepted);
          CHECK_THAT(again.reason, Catch::Contains("nothing is isolated in group gyro"));
        }
      }
    }
  }
}

SCENARIO("isolations restored at start: out of the estimate at once, ISOLATED, not logged as new", "[service][commands]") {
  Fixture f("aux_sensor");
  CHECK(f.engine.restore_isolations(0, {1, 9, 1}) == std::vector<int>{1});  // 9: no such main; 1 once
  f.epochs(20);
  CHECK(f.health().state == GroupState::isolated);
  CHECK(f.health().isolated_channels == std::vector<int>{1});
  CHECK(f.health().channels[1].state == ChannelState::isolated);
  CHECK(f.last_mask == 0xD);
  CHECK(f.handed_out.empty());  // nothing new to persist
  CHECK_FALSE(f.logged("isolated sensor"));
  WHEN("cleared") {
    CHECK(f.run(clear(-1)).accepted);
    f.epochs(20);
    CHECK(f.health().state == GroupState::nominal);
    CHECK(f.handed_out == std::vector<std::vector<int>>{{}});
  }
}

SCENARIO("RECALIBRATE re-creates a calibrating strategy and is refused for one that does not calibrate", "[service][commands]") {
  Fixture aux("aux_sensor");
  aux.epochs(10);
  CommandRequest r;
  r.kind = CommandRequest::Kind::recalibrate;
  const auto no = aux.run(r);
  CHECK_FALSE(no.accepted);
  CHECK_THAT(no.reason, Catch::Contains("strategy aux_sensor does not calibrate"));
  Fixture imu("quadrotor_mimu");  // imu_array: calibrates each unit online
  imu.epochs(10);
  const auto yes = imu.run(r);
  CHECK(yes.accepted);
  CHECK_THAT(yes.reason, Catch::Contains("imu_array re-created: calibration restarts"));
  imu.epochs(1);  // the new strategy's first report goes out as a change: calibrating again
  CHECK(imu.logged("calibration none -> calibrating"));
}

SCENARIO("SWITCH_STRATEGY: same hardware accepted, isolations kept; other hardware or a failing plugin refused", "[service][commands]") {
  Fixture f("aux_sensor", 2, 3.0);
  f.epochs(500);
  REQUIRE(f.health().isolated_channels == std::vector<int>{2});
  SECTION("other hardware: refused, saying what differs") {
    const auto res = f.run(switch_to(groups_dir() + "five_main.yaml"));
    CHECK_FALSE(res.accepted);
    CHECK_THAT(res.reason, Catch::Contains("other hardware") && Catch::Contains("main channels 4 -> 5") &&
                               Catch::Contains("aux_sensor still running"));
    CHECK(f.health().strategy == "aux_sensor");
  }
  SECTION("a plugin that refuses its settings: refused with its error, the old strategy runs on") {
    const auto res = f.run(switch_to(edited_group("parity_glr", "false_alarms_per_hour: 0.001", "false_alarms_per_hour: -1")));
    CHECK_FALSE(res.accepted);
    CHECK_THAT(res.reason, Catch::StartsWith("strategy aux_sensor still running: ") && Catch::Contains("false_alarms_per_hour"));
    CHECK(f.health().strategy == "aux_sensor");
  }
  SECTION("parity_glr, same hardware: accepted, health names it, the isolation stays") {
    const auto res = f.run(switch_to(groups_dir() + "parity_glr.yaml"));
    CHECK(res.accepted);
    CHECK_THAT(res.reason, Catch::Contains("aux_sensor -> parity_glr"));
    f.epochs(50);
    CHECK(f.health().strategy == "parity_glr");
    CHECK(f.health().isolated_channels == std::vector<int>{2});
    CHECK(f.health().state == GroupState::isolated);
  }
}
