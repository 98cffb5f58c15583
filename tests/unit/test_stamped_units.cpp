// Units on their own clocks in the service: GroupMonitor::on_unit_stamped resamples each unit's
// stamped samples onto the group's grid (UnitRetimer) and feeds the aligner; bad stamps are
// counted, never change the estimate; the service config's timing, retiming and ros2_imu keys.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <limits>
#include <string>

#include "fdi/config/reader.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/runtime/group_monitor.hpp"
#include "fdi/service/service_config.hpp"

using namespace fdi;

namespace {
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kBase = 1'800'000'000'000'000'000;  // a wall-clock-like instant [ns]

GroupModel quadrotor() { return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/quadrotor_mimu.yaml"); }

AlignerConfig aligner() {
  AlignerConfig a;
  a.timeout_ns = 200 * kMs;
  a.stale_ns = 500 * kMs;
  return a;
}

/// Unit u's reading at true time t [s]: a slow rotation common to all units, plus a per-axis offset.
void reading(int u, double t_s, double* v) {
  for (int a = 0; a < 3; ++a) v[a] = 5.0 * std::sin(0.7 * t_s + a) + 0.01 * u;
}

std::string write_config(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("fdi-unit-" + std::to_string(::getpid()) + "-" + name)).string();
  std::ofstream(path) << text;
  return path;
}

/// Loads `yaml` as service config file `name`: it must fail with `what`, naming the file.
void expect_service_error(const std::string& name, const std::string& yaml, const std::string& what) {
  const auto p = write_config(name, yaml);
  try {
    config::load_service(p);
    FAIL("accepted: " << yaml);
  } catch (const config::ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains(what));
    CHECK_THAT(std::string(e.what()), Catch::Contains(name + ":"));
  }
}
}  // namespace

TEST_CASE("units at their own rates and phases reach the group on one grid", "[stamped_units]") {
  GroupMonitor mon("imu", quadrotor(), nullptr, aligner());
  // four units at 100, 333, 1000 and 1600 Hz with their own phases, 2 s
  const double rates[4] = {100.0, 333.0, 1000.0, 1600.0};
  const double phases_s[4] = {0.0031, 0.0007, 0.0002, 0.00041};
  std::vector<RecoveredEstimate> out;
  long produced = 0;
  std::int64_t now = 0;
  for (int step = 0; step < 2000; ++step) {  // 1 ms steps of the receiver's clock
    const double t_s = step * 1e-3;
    for (int u = 0; u < 4; ++u) {
      const double period_s = 1.0 / rates[u];
      // every sample of unit u due in (t - 1 ms, t]
      for (long n = static_cast<long>(std::ceil((t_s - 1e-3 - phases_s[u]) / period_s)); phases_s[u] + static_cast<double>(n) * period_s <= t_s; ++n) {
        const double ts = phases_s[u] + static_cast<double>(n) * period_s;
        if (ts <= t_s - 1e-3) continue;
        double v[3];
        reading(u, ts, v);
        const auto stamp = kBase + static_cast<std::int64_t>(std::llround(ts * 1e9));
        CHECK(mon.on_unit_stamped(u, v, stamp, kBase + step * kMs, now) == SampleVerdict::accepted);
      }
    }
    now += kMs;
    produced += mon.process(now, out);
  }
  const GroupHealth& h = mon.health(now);
  // 120 Hz grid over ~2 s: about 240 epochs, every one complete (no unit missing)
  CHECK(produced > 200);
  CHECK(h.rejected.incomplete_epochs <= 1);  // (the first: a unit whose first sample came later)
  CHECK(h.rejected.out_of_order == 0);
  // each epoch's values are the readings at the grid instant k x period (interpolated)
  const GroupMonitor& m = mon;
  REQUIRE(m.retimer(0) != nullptr);
  CHECK(m.retimer(0)->config().period_ns == grid_period_ns(120.0));
  // the estimate tracks the common rotation at the estimate's own grid instant
  const RecoveredEstimate& last = out.back();
  const double t_last_s = static_cast<double>(static_cast<std::int64_t>(last.epoch) * grid_period_ns(120.0) - kBase) * 1e-9;
  double truth[3];
  reading(0, t_last_s, truth);
  for (int a = 0; a < 3; ++a) CHECK(std::abs(last.estimate[a] - (truth[a] + 0.015)) < 0.05);
  CHECK(last.source_timestamp_ns == static_cast<std::int64_t>(last.input_epoch) * grid_period_ns(120.0));
}

TEST_CASE("bad stamps of a unit are counted on its channels and change nothing", "[stamped_units]") {
  GroupMonitor mon("imu", quadrotor(), nullptr, aligner());
  double v[3] = {1.0, 2.0, 3.0};
  const std::int64_t t = kBase + 10 * kMs;
  REQUIRE(mon.on_unit_stamped(1, v, t, t, 0) == SampleVerdict::accepted);
  CHECK(mon.on_unit_stamped(1, v, t, t, 0) == SampleVerdict::duplicate);                 // repeated
  CHECK(mon.on_unit_stamped(1, v, t - kMs, t, 0) == SampleVerdict::out_of_order);        // backwards
  CHECK(mon.on_unit_stamped(1, v, t + 5000 * kMs, t, 0) == SampleVerdict::out_of_order);  // 5 s ahead of the clock
  double bad[3] = {1.0, std::numeric_limits<double>::quiet_NaN(), 3.0};
  CHECK(mon.on_unit_stamped(1, bad, t + kMs, t, 0) == SampleVerdict::nan);
  CHECK(mon.on_unit_stamped(9, v, t + kMs, t, 0) == SampleVerdict::unknown_channel);  // no unit 9
  const GroupHealth& h = mon.health(0);
  CHECK(h.rejected.duplicate == 3);     // the unit's three channels
  CHECK(h.rejected.out_of_order == 6);  // twice
  CHECK(h.rejected.nan == 1);           // its y channel only
  CHECK(h.rejected.unknown_channel == 1);
  CHECK(h.channels[3].rejected == 3);  // imu2 x: duplicate, backward, future
  CHECK(h.channels[4].rejected == 4);  // imu2 y: and the NaN
  // the retimer still holds the first sample: the next good one after it is taken
  CHECK(mon.retimer(1)->last_stamp_ns() == t);
  CHECK(mon.on_unit_stamped(1, v, t + 2 * kMs, t + 2 * kMs, 0) == SampleVerdict::accepted);
}

TEST_CASE("the service config's timing, retiming and ros2_imu keys", "[stamped_units][config]") {
  const std::string group = std::string(FDI_SOURCE_DIR) + "/configs/groups/quadrotor_mimu.yaml";
  SECTION("the shipped ROS 2 config reads the four units from rt/imu1..4/data") {
    const config::ServiceConfig s = config::load_service(std::string(FDI_SOURCE_DIR) + "/configs/ros2/quadrotor_mimu.yaml");
    REQUIRE(s.groups.size() == 2);
    const config::ServiceGroup& g = s.groups[0];
    CHECK(g.id == "quadrotor_mimu");
    CHECK(g.stamped);
    CHECK_FALSE(g.ros2_imu_reliable);
    REQUIRE(g.ros2_imu_topics.size() == 4);
    CHECK(g.ros2_imu_topics[0] == "imu1/data");
    CHECK(g.ros2_imu_topics[3] == "imu4/data");
    // the same messages' linear_acceleration: the accelerometer group, paired for /fdi/quadrotor_mimu/imu
    const config::ServiceGroup& a = s.groups[1];
    CHECK(a.id == "quadrotor_mimu_accel");
    CHECK(a.quantity == config::Quantity::specific_force);
    CHECK(a.ros2_imu_topics == g.ros2_imu_topics);
    CHECK(g.paired_accelerometers == 1);
    CHECK(a.paired_accelerometers == -1);
    CHECK(s.ros2_diagnostics);
    CHECK(s.ros2_imu);
    CHECK(s.ros2_health);
    CHECK(s.ros2_calibration);
  }
  SECTION("one topic feeds a gyro unit and an accelerometer unit, no more; paired_accelerometers names an accelerometer group") {
    const std::string accel = std::string(FDI_SOURCE_DIR) + "/configs/groups/quadrotor_mimu_accel.yaml";
    auto body = [&](const std::string& gyro_extra, const std::string& accel_qos, const std::string& second_quantity) {
      return "service:\n  groups:\n    - id: imu\n      config: " + group +
             "\n      ros2_imu: {topics: {imu1: /imu1/data}}\n" + gyro_extra + "    - id: acc\n      quantity: " + second_quantity +
             "\n      config: " + (second_quantity == "specific_force" ? accel : group) + "\n      ros2_imu: {" + accel_qos +
             "topics: {imu1: /imu1/data}}\n";
    };
    const config::ServiceConfig s = config::load_service(write_config("paired_ok.yaml", body("      paired_accelerometers: acc\n", "", "specific_force")));
    CHECK(s.groups[0].paired_accelerometers == 1);
    CHECK(s.groups[1].ros2_imu_topics[0] == "imu1/data");
    auto fails = [&](const std::string& yaml, const std::string& what) { expect_service_error("paired_bad.yaml", yaml, what); };
    fails(body("", "", "angular_rate"), "of group imu, of the same quantity");
    fails(body("", "qos: default, ", "specific_force"), "with another qos");
    fails(body("      paired_accelerometers: nobody\n", "", "specific_force"), "no group 'nobody'");
    fails(body("      paired_accelerometers: imu\n", "", "specific_force"), "is not an accelerometer group");
  }
  SECTION("timing stamp without ROS 2 topics; retiming's values") {
    const auto p = write_config("stamped_ok.yaml",
                                "service:\n  groups:\n    - id: imu\n      config: " + group +
                                    "\n      timing: stamp\n      retiming: {max_gap_ms: 80, future_tolerance_ms: 20}\n");
    const config::ServiceConfig s = config::load_service(p);
    CHECK(s.groups[0].stamped);
    CHECK(s.groups[0].max_gap_ms == 80);
    CHECK(s.groups[0].future_tolerance_ms == 20);
    CHECK_FALSE(s.groups[0].reads_ros2_imu());
  }
  SECTION("errors name the file, line and key") {
    auto fails = [&](const std::string& body, const std::string& what) {
      expect_service_error("stamped_bad.yaml", "service:\n  groups:\n    - id: imu\n      config: " + group + "\n" + body, what);
    };
    fails("      ros2_imu: {topics: {imu9: /imu9/data}}\n", "has no unit 'imu9'");
    fails("      ros2_imu: {topics: {imu1: /imu1/data, imu2: /imu1/data}}\n", "read for another unit already");
    fails("      ros2_imu: {topics: {imu1: '/imu 1'}}\n", "not a ROS 2 topic name");
    fails("      ros2_imu: {qos: fast, topics: {imu1: /a}}\n", "unknown QoS profile 'fast'");
    fails("      timing: epoch\n      ros2_imu: {topics: {imu1: /a}}\n", "timing must be stamp");
    fails("      timing: sometimes\n", "unknown timing 'sometimes'");
    fails("      retiming: {max_gap_ms: 10}\n", "retiming applies to timing: stamp only");
  }
}
