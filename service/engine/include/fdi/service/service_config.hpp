#pragma once
// The service's config schema (configs/service.yaml), through the generic reader.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "fdi/config/reader.hpp"
#include "fdi/config/security_config.hpp"
#include "fdi/config/wire_group.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/runtime/epoch_aligner.hpp"

namespace fdi::config {

/// One group the service runs: a wire id, the quantity and its group model (with plugin).
struct ServiceGroup {
  std::string id;
  Quantity quantity = Quantity::angular_rate;
  GroupModel group;
  std::string source;  // "file:line" of the entry
  /// `timing: stamp`: the group's units share no epoch counter; each unit sample is placed by
  /// its timestamp and resampled onto the group's epoch grid (GroupMonitor::on_unit_stamped;
  /// docs/ros2.md, "Units on their own clocks"). `epoch` (default): samples carry the epoch.
  bool stamped = false;
  /// `retiming: {max_gap_ms, future_tolerance_ms}` (stamp timing): no interpolation across a
  /// longer gap; a stamp further ahead of the service's clock is a bad sample.
  long max_gap_ms = 50;
  long future_tolerance_ms = 1000;
  /// `ros2_imu: {qos, topics: {<unit name>: <ROS 2 topic>}}`: units read from
  /// sensor_msgs/msg/Imu (DDS topic rt/<topic>, header.stamp as the sample's time; implies
  /// stamp timing); per unit of the group model, "" = none (it comes on fdi/unit_sample).
  std::vector<std::string> ros2_imu_topics;
  bool ros2_imu_reliable = false;  // qos: default (RELIABLE, ROS 2's default profile); else sensor_data
  /// `paired_accelerometers: <group id>` (a gyro group's entry): that accelerometer group's
  /// estimate is the linear_acceleration of this group's rt/fdi/<id>/imu; its index in
  /// ServiceConfig::groups, -1 none.
  int paired_accelerometers = -1;
  bool reads_ros2_imu() const {
    for (const auto& t : ros2_imu_topics)
      if (!t.empty()) return true;
    return false;
  }
};

/// configs/service.yaml
struct ServiceConfig {
  std::string name = "fdi-service";
  int domain_id = 0;
  std::string log_level = "info";
  long heartbeat_ms = 1000;        // health is also published at this period
  long deadline_ms = 200;          // DDS deadline per sample instance; also the stale timeout
  long liveliness_lease_ms = 1000; // writers of samples assert liveliness within this lease
  AlignerConfig alignment;         // buffer_epochs, timeout (stale_ns follows deadline_ms)
  std::vector<ServiceGroup> groups;
  SecurityConfig security;         // DDS Security (off unless `security:` is given; docs/security.md)
  /// Where each group's isolations are persisted (resolved against the config's directory);
  /// "" = not set (fdi-service's --state-dir, then $STATE_DIRECTORY; else persistence is off).
  std::string state_dir;
  /// Operator commands (fdi/command) on a domain without DDS Security: refused unless true.
  bool allow_unsecured_commands = false;
  /// Receive only the listed groups' samples (a content filter on group_id: a fleet shards
  /// across instances without an unknown_group flood). false: every group's samples reach the
  /// service and the others count as rejected.unknown_group (diagnosis: who else publishes).
  bool group_filter = true;
  std::string config_dir;          // the config file's directory (SWITCH_STRATEGY's relative files)
  /// The Prometheus endpoint's "IPV4:PORT" (`metrics: {listen: ...}`, or --metrics-listen;
  /// port 0: any free one, logged); "" = no endpoint.
  std::string metrics_listen;
  // Hot standby (docs/service.md, "Hot standby"): of the instances serving the same groups, the
  // strongest live one owns a group's fdi/health, fdi/recovered and fdi/calibration.
  std::uint32_t ownership_strength = 0;  // the strongest live instance owns a group's outputs
  /// `output_ownership`: shared (default: the outputs are SHARED, any reader gets them, ROS 2
  /// and default-QoS readers included; the instances agree on the owner over fdi/standby and
  /// only it writes) or exclusive (the outputs are EXCLUSIVE, every instance writes, DDS gives
  /// readers the strongest live writer's samples; readers must ask for EXCLUSIVE).
  bool exclusive_outputs = false;
  /// An instance with ownership_strength > 0 writes nothing for this long after its start and
  /// after a stall of its worker (it was stopped or starved), while it adopts the isolations the
  /// serving instance reports and its own pipeline warms up: it takes over without a flap.
  long takeover_warmup_ms = 2000;
  /// Adopt the owning instance's isolations on a domain without DDS Security (where any
  /// participant can write fdi/health, and so isolate a healthy sensor here): off by default.
  bool adopt_unsecured_isolations = false;
  /// `ros2: {diagnostics: true}`: each group's status on ROS 2's /diagnostics (rt/diagnostics,
  /// diagnostic_msgs/DiagnosticArray) on every health change and at least at 1 Hz, written
  /// only by the instance that owns the group (docs/ros2.md).
  bool ros2_diagnostics = false;
  /// `ros2: {imu: true}`: each gyro group's recovered rate on rt/fdi/<group id>/imu
  /// (sensor_msgs/msg/Imu, ROS 2's sensor-data QoS), by the owner only; `frame_id` its frame.
  bool ros2_imu = false;
  /// `ros2: {health: true, calibration: true}`: each group's health and calibration as the
  /// fdi_msgs ROS 2 package has them, on rt/fdi/<group id>/health and .../calibration
  /// (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, no key), by the owner only.
  bool ros2_health = false;
  bool ros2_calibration = false;
  std::string ros2_frame_id = "base_link";
};

/// Why `address` is not a metrics listen address "IPV4:PORT" (port 0..65535), "" when it is.
std::string listen_address_problem(const std::string& address);

/// The value of a `service:` key.
ServiceConfig service_from(const Node& c);
/// A group entry's inputs (`timing`, `retiming`, `ros2_imu`) into g, whose group model is read;
/// `cfg` is its `config` node (named in errors), `ros2_topics` the topics read so far, each with
/// the group that reads it: a topic is read by one unit of a gyro group and one of an
/// accelerometer group at most (its angular_velocity and its linear_acceleration), with one QoS.
struct Ros2TopicUse {
  std::string group_id;
  Quantity quantity = Quantity::angular_rate;
  bool reliable = false;
};
void group_inputs_from(const Node& item, const Node& cfg, std::map<std::string, Ros2TopicUse>& ros2_topics, ServiceGroup& g);
ServiceConfig load_service(const std::string& path);
ServiceConfig parse_service(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

}  // namespace fdi::config
