// The wire library's names of the IDL enumerators are the core's (the monitor links no core);
// the guarded type support's count of payloads that do not decode.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstring>
#include <map>
#include <string>

#include "fdi/dds/convert.hpp"
#include "fdiPubSubTypes.h"
#include "ros2_msgsPubSubTypes.h"
#include "fdi/config/group_config.hpp"
#include "fdi/dds/guarded_type.hpp"
#include "fdi/dds/wire.hpp"

using namespace fdi;

TEST_CASE("the wire's enumerator names are the core's, value by value", "[service][wire]") {
  for (auto s : {GroupState::nominal, GroupState::fault_detected, GroupState::isolated, GroupState::degraded, GroupState::stale})
    CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(s))) == to_string(s));
  for (auto s : {ChannelState::ok, ChannelState::suspect, ChannelState::isolated, ChannelState::stale})
    CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(s))) == to_string(s));
  for (auto c : {FaultClass::none, FaultClass::step, FaultClass::ramp, FaultClass::stuck, FaultClass::spike, FaultClass::noise_increase})
    CHECK(std::string(fdi::dds::to_string(static_cast<fdi::msg::FaultClass>(c))) == to_string(c));
  CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(config::Quantity::angular_rate))) == "angular_rate_deg_s");
  CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(config::Quantity::specific_force))) == "specific_force_m_s2");
}

TEST_CASE("Guarded counts a payload that does not decode once, whether Fast DDS decodes it once or twice", "[service][wire]") {
  std::atomic<std::uint64_t> undecodable{0};
  fdi::dds::Guarded<fdi::msg::SamplePubSubType> type(&undecodable);
  // a valid header and group id, then the message ends
  auto garbled = [](eprosima::fastrtps::rtps::SerializedPayload_t& p) {
    const unsigned char bytes[] = {0x00, 0x01, 0x00, 0x00, 5, 0, 0, 0, 'g', 'y', 'r', 'o', 0};
    std::memcpy(p.data, bytes, sizeof bytes);
    p.length = sizeof bytes;
  };
  eprosima::fastrtps::rtps::SerializedPayload_t a(64), b(64);
  garbled(a);
  garbled(b);
  fdi::msg::Sample taken;
  void* key_object = type.createData();  // what a reader history decodes into to find the instance

  CHECK_FALSE(type.deserialize(&a, key_object));  // received: counted
  CHECK(undecodable.load() == 1);
  CHECK_FALSE(type.deserialize(&a, &taken));      // the same change taken: not again
  CHECK(undecodable.load() == 1);
  CHECK_FALSE(type.deserialize(&b, &taken));      // only taken (its writer sent the key hash): counted
  CHECK(undecodable.load() == 2);
  CHECK_FALSE(type.deserialize(&b, &taken));      // another change in b's buffer, only taken
  CHECK(undecodable.load() == 3);

  // a good sample decodes and counts nothing
  fdi::msg::Sample s;
  s.group_id("gyro");
  s.channel_id(3);
  s.value(1.5);
  eprosima::fastrtps::rtps::SerializedPayload_t good(type.getSerializedSizeProvider(&s)());
  REQUIRE(type.serialize(&s, &good));
  CHECK(type.deserialize(&good, key_object));
  CHECK(type.deserialize(&good, &taken));
  CHECK(taken.channel_id() == 3);
  CHECK(undecodable.load() == 3);
  type.deleteData(key_object);
}

TEST_CASE("rt/diagnostics: a group's status as ROS tools read it", "[service][wire][ros2]") {
  const GroupModel units = config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/quadrotor_mimu.yaml");
  const GroupModel sensors = config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/aux_sensor.yaml");
  SECTION("levels: OK, WARN, ERROR, STALE as diagnostic_msgs defines them") {
    CHECK(fdi::dds::diagnostic_level(GroupState::nominal) == 0);
    CHECK(fdi::dds::diagnostic_level(GroupState::fault_detected) == 1);
    CHECK(fdi::dds::diagnostic_level(GroupState::degraded) == 1);
    CHECK(fdi::dds::diagnostic_level(GroupState::isolated) == 2);
    CHECK(fdi::dds::diagnostic_level(GroupState::stale) == 3);
  }
  SECTION("an isolated unit axis is named by unit and axis, every key-value is there") {
    GroupHealth h;
    h.state = GroupState::isolated;
    h.statistic = 12.5;
    h.threshold = 4.0;
    h.strategy = "imu_array";
    // imu2's y axis: channel 3 * 1 + 1 of four 3-axis units
    h.isolated_channels = {4};
    h.isolated_channel = 4;
    diagnostic_msgs::msg::dds_::DiagnosticStatus_ s;
    fdi::dds::fill_diagnostic_status(s, "quadrotor_mimu", units, h, "fdi-a");
    CHECK(s.level() == 2);
    CHECK(s.name() == "fdi/quadrotor_mimu");
    CHECK(s.hardware_id() == "quadrotor_mimu");
    CHECK(s.message() == "ISOLATED: " + units.units[1].name + " y");
    std::map<std::string, std::string> kv;
    for (const auto& v : s.values()) kv[v.key()] = v.value();
    CHECK(kv["state"] == "ISOLATED");
    CHECK(kv["statistic"] == "12.5");
    CHECK(kv["threshold"] == "4");
    CHECK(kv["strategy"] == "imu_array");
    CHECK(kv["isolated_channels"] == units.units[1].name + " y");
    CHECK(kv["owner"] == "fdi-a");
  }
  SECTION("single-axis sensors by number; nothing isolated: the state alone") {
    GroupHealth h;
    h.state = GroupState::isolated;
    h.isolated_channels = {2, 4};
    diagnostic_msgs::msg::dds_::DiagnosticStatus_ s;
    fdi::dds::fill_diagnostic_status(s, "gyro", sensors, h, "x");
    CHECK(s.message() == "ISOLATED: sensor 3, sensor 5");
    h.state = GroupState::stale;  // the samples stopped: the isolation stands
    fdi::dds::fill_diagnostic_status(s, "gyro", sensors, h, "x");
    CHECK(s.level() == 3);
    CHECK(s.message() == "STALE, isolated: sensor 3, sensor 5");
    h.state = GroupState::nominal;
    h.isolated_channels.clear();
    fdi::dds::fill_diagnostic_status(s, "gyro", sensors, h, "x");
    CHECK(s.level() == 0);
    CHECK(s.message() == "NOMINAL");
    std::map<std::string, std::string> kv;
    for (const auto& v : s.values()) kv[v.key()] = v.value();
    CHECK(kv["isolated_channels"] == "none");
  }
  SECTION("the type is registered under ROS 2's DDS name, keyless") {
    diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType t;
    CHECK(std::string(t.getName()) == "diagnostic_msgs::msg::dds_::DiagnosticArray_");
    CHECK_FALSE(t.m_isGetKeyDefined);
    sensor_msgs::msg::dds_::Imu_PubSubType imu;
    CHECK(std::string(imu.getName()) == "sensor_msgs::msg::dds_::Imu_");
  }
}

TEST_CASE("fdi_msgs: a group's health and calibration as ROS 2 nodes read them", "[service][wire][ros2]") {
  const GroupModel units = config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/quadrotor_mimu.yaml");
  GroupHealth h;
  h.state = GroupState::isolated;
  h.statistic = 7.5;
  h.threshold = 3.0;
  h.strategy = "imu_array";
  h.isolated_channels = {4};  // imu2 y
  h.isolated_channel = 4;
  h.channels.resize(12);
  h.channels[4].state = ChannelState::isolated;
  h.channels[4].rejected = 9;
  h.rejected.out_of_order = 5;
  fdi::msg::Health native;
  fdi::dds::fill_health(native, "quadrotor_mimu", config::Quantity::angular_rate, h, {1, 2, 3}, 42);
  fdi_msgs::msg::dds_::Health_ m;
  fdi::dds::fill_ros2_health(m, native, units, "fdi-a");
  // the constants of ros2/fdi_msgs/msg/*.msg are the native enumerators' numbers
  CHECK(m.state() == fdi_msgs::msg::dds_::Health_Constants::ISOLATED);
  CHECK(m.quantity() == fdi_msgs::msg::dds_::Health_Constants::ANGULAR_RATE_DEG_S);
  CHECK(m.group_id() == "quadrotor_mimu");
  CHECK(m.header().frame_id() == "quadrotor_mimu");
  CHECK(fdi::dds::ros_time_ns(m.header().stamp()) == native.timestamp_ns());
  CHECK(m.message_seq() == 42);
  CHECK(m.statistic() == 7.5);
  CHECK(m.threshold() == 3.0);
  CHECK(m.strategy() == "imu_array");
  CHECK(m.owner() == "fdi-a");
  REQUIRE(m.isolated_channels() == std::vector<std::uint16_t>{4});
  REQUIRE(m.isolated_channel_names().size() == 1);
  CHECK(m.isolated_channel_names()[0] == units.units[1].name + " y");
  REQUIRE(m.channels().size() == 12);
  CHECK(m.channels()[4].name() == units.units[1].name + " y");
  CHECK(m.channels()[4].state() == fdi_msgs::msg::dds_::ChannelStatus_Constants::CHANNEL_ISOLATED);
  CHECK(m.channels()[4].rejected_samples() == 9);
  CHECK(m.channels()[0].name() == units.units[0].name + " x");
  CHECK(m.rejected().out_of_order() == 5);
  CHECK(m.rejected().unknown_group() == 1);
  CHECK(m.rejected().undecodable() == 3);
  CalibrationReport r;
  r.k = 600;
  r.state = CalibrationState::tracking;
  r.entries.push_back({"bias_deg_s", 1, 4, 0.25, 0.01});
  fdi::msg::Calibration nc;
  fdi::dds::fill_calibration(nc, "quadrotor_mimu", r);
  fdi_msgs::msg::dds_::Calibration_ c;
  fdi::dds::fill_ros2_calibration(c, nc, "fdi-a");
  CHECK(c.state() == fdi_msgs::msg::dds_::Calibration_Constants::TRACKING);
  CHECK(c.epoch() == 600);
  REQUIRE(c.items().size() == 1);
  CHECK(c.items()[0].name() == "bias_deg_s");
  CHECK(c.items()[0].channel_id() == 4);
  CHECK(c.items()[0].sigma() == 0.01);
  fdi_msgs::msg::dds_::Health_PubSubType t;
  CHECK(std::string(t.getName()) == "fdi_msgs::msg::dds_::Health_");
  CHECK_FALSE(t.m_isGetKeyDefined);
}

TEST_CASE("rt/fdi/<group>/imu: a paired accelerometer group's estimate of the same instant is its linear_acceleration",
          "[service][wire][ros2]") {
  RecoveredEstimate w;
  w.epoch = 100;
  w.input_epoch = 102;                     // filters 2 samples behind
  w.source_timestamp_ns = 2'000'000'000;   // of epoch 102 at 100 Hz: epoch 100 at 1.98 s
  w.estimate = Eigen::Vector3d(10.0, 0.0, 0.0);
  w.covariance_deg2_s2 = Eigen::Matrix3d::Identity() * 0.01;
  sensor_msgs::msg::dds_::Imu_ m;
  fdi::dds::fill_ros2_imu(m, w, "base_link", 100.0);
  CHECK(fdi::dds::ros_time_ns(m.header().stamp()) == 1'980'000'000);
  CHECK(m.linear_acceleration_covariance()[0] == -1.0);
  RecoveredEstimate a;
  a.epoch = a.input_epoch = 99;  // 1.99 s: one period after the gyro estimate's instant
  a.source_timestamp_ns = 1'990'000'000;
  a.estimate = Eigen::Vector3d(0.1, -0.2, 9.81);
  a.covariance_deg2_s2 = Eigen::Matrix3d::Identity() * 0.04;
  fdi::dds::fill_ros2_imu_linear_acceleration(m, a, 100.0);
  CHECK(m.linear_acceleration().z() == 9.81);
  CHECK(m.linear_acceleration_covariance()[0] == 0.04);  // (m/s^2)^2, as it is
  CHECK(m.linear_acceleration_covariance()[1] == 0.0);
  CHECK(fdi::dds::gives(m, false));
  // one that is not for this instant (3 periods away) is not given
  fdi::dds::fill_ros2_imu(m, w, "base_link", 100.0);
  a.source_timestamp_ns = 2'010'000'000;
  fdi::dds::fill_ros2_imu_linear_acceleration(m, a, 100.0);
  CHECK(m.linear_acceleration().z() == 0.0);
  CHECK(m.linear_acceleration_covariance()[0] == -1.0);
  CHECK_FALSE(fdi::dds::gives(m, false));
  CHECK(fdi::dds::gives(m, true));
}
