#pragma once
// What the service, the simulator, the monitor and the benchmark share on the wire: topic
// names, QoS, clocks, the participant and the IDL enumerators' names (docs/wire-contract.md).
// Only the IDL types and Fast DDS: no FDI pipeline (conversions from the core: convert.hpp).
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fdi.h"
#include "fdi/config/security_config.hpp"

namespace fdi::dds {

inline constexpr const char* kSampleTopic = "fdi/sample";
inline constexpr const char* kUnitSampleTopic = "fdi/unit_sample";
inline constexpr const char* kHealthTopic = "fdi/health";
inline constexpr const char* kRecoveredTopic = "fdi/recovered";
inline constexpr const char* kCalibrationTopic = "fdi/calibration";
/// Hot standby's arbitration among service instances (output_ownership: shared): every instance
/// writes its groups' health here with EXCLUSIVE ownership and its strength, and reads it back;
/// the instance whose samples it gets owns the group and is the only one writing fdi/health,
/// fdi/recovered and fdi/calibration (SHARED) for it. Not for applications.
inline constexpr const char* kStandbyTopic = "fdi/standby";
inline constexpr const char* kCommandTopic = "fdi/command";
inline constexpr const char* kCommandReplyTopic = "fdi/command_reply";
/// ROS 2's /diagnostics on DDS (ROS 2 prefixes its topics with rt/), type
/// diagnostic_msgs::msg::dds_::DiagnosticArray_ (ros2/idl/ros2_msgs.idl).
inline constexpr const char* kDiagnosticsTopic = "rt/diagnostics";
/// A group's recovered rate as ROS 2's sensor_msgs/msg/Imu: topic /fdi/<group id>/imu.
inline std::string ros2_imu_topic(const std::string& group_id) { return "rt/fdi/" + group_id + "/imu"; }
/// A group's health and calibration as the fdi_msgs ROS 2 interface package has them
/// (ros2/fdi_msgs): topics /fdi/<group id>/health and /fdi/<group id>/calibration, keyless.
inline std::string ros2_health_topic(const std::string& group_id) { return "rt/fdi/" + group_id + "/health"; }
inline std::string ros2_calibration_topic(const std::string& group_id) { return "rt/fdi/" + group_id + "/calibration"; }
/// The DDS topic of a ROS 2 topic name ("/imu1/data" or "imu1/data" -> "rt/imu1/data").
inline std::string ros2_dds_topic(const std::string& ros2_name) {
  return "rt/" + (!ros2_name.empty() && ros2_name.front() == '/' ? ros2_name.substr(1) : ros2_name);
}

/// Wall clock [ns since the Unix epoch]: the timestamps on the wire (comparable across processes).
inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}
/// Monotonic clock [ns]: timeouts and staleness inside one process.
inline std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct SampleQos {
  long deadline_ms = 200;          // reader: requested; writer: offered (must be <= the reader's)
  long liveliness_lease_ms = 1000;
  int depth = 64;                  // KEEP_LAST per channel instance
  bool keep_all = false;           // writer only: KEEP_ALL, write() waits for the readers' acks
                                   // (lossless bursts; a real-time source never blocks: false)
};

/// Samples (fdi/sample and fdi/unit_sample alike): RELIABLE (a lost epoch costs a filter
/// restart), KEEP_LAST per instance, VOLATILE, with a deadline and an automatic liveliness
/// lease so a dead publisher is noticed.
eprosima::fastdds::dds::DataWriterQos sample_writer_qos(const SampleQos& q);
eprosima::fastdds::dds::DataReaderQos sample_reader_qos(const SampleQos& q);
/// What a service instance's output writers offer (fdi/health, fdi/recovered, fdi/calibration):
/// hot standby by EXCLUSIVE ownership (docs/wire-contract.md, "Hot standby").
/// The lease a service's participant announces (every quarter of it; Fast DDS's default is
/// 20 s): every reader, of any DDS implementation and with any QoS, drops a dead or stopped
/// service after it, and with it the ownership of its groups: the next instance's samples are
/// taken. (A writer liveliness lease would be the DDS way, but Fast DDS 2.9.1 readers were
/// measured not to time out an AUTOMATIC writer of a SIGKILLed process before its participant
/// lease: tests/standby.)
inline constexpr long kServiceParticipantLeaseMs = 1000;
/// With DDS Security: the handshakes (PKI-DH, signatures) of a slow process (an ASan build on a
/// loaded machine) can take longer than 1 s, and two secured tests were seen not to match in
/// 20 s with the 1 s lease; secured services announce this one (failover ~5 s).
inline constexpr long kSecuredServiceParticipantLeaseMs = 5000;
inline long service_participant_lease_ms(bool secured) {
  return secured ? kSecuredServiceParticipantLeaseMs : kServiceParticipantLeaseMs;
}
/// Who arbitrates among the service instances that write a group's outputs
/// (docs/wire-contract.md, "Hot standby"): the instances themselves (shared, the default: any
/// reader receives the outputs, ROS 2 and default-QoS readers included; the instances agree on
/// an owner through fdi/standby and only the owner writes), or DDS (exclusive: every instance
/// writes, readers must ask for EXCLUSIVE ownership and get the strongest live writer's samples).
enum class Ownership { shared, exclusive };
const char* to_string(Ownership o);
struct OutputQos {
  Ownership ownership = Ownership::shared;
  std::uint32_t ownership_strength = 0;  // the highest-strength live writer of a group is its owner
  long participant_lease_ms = kServiceParticipantLeaseMs;  // service_participant_lease_ms()
  long heartbeat_ms = 1000;              // health of every group at least this often; the offered
                                         // deadline is 2 x heartbeat_ms + participant_lease_ms:
                                         // the longest wait for health, a failover included (the
                                         // owner's last heartbeat, its lease, the next one's)
};
/// Health: RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1 per group: a late joiner of the same QoS gets
/// the state at once (a VOLATILE one, as with default QoS, gets it when the service sees it
/// match: it republishes then). Ownership as OutputQos says (an EXCLUSIVE writer and a SHARED
/// reader do not match, nor the reverse: readers of an exclusive deployment ask for EXCLUSIVE);
/// the offered deadline above.
eprosima::fastdds::dds::DataWriterQos health_writer_qos(const OutputQos& q = {});
eprosima::fastdds::dds::DataReaderQos health_reader_qos(Ownership o = Ownership::shared);
/// Calibration: as health (the current estimates, at once for a late joiner), with no deadline.
eprosima::fastdds::dds::DataWriterQos calibration_writer_qos(const OutputQos& q = {});
eprosima::fastdds::dds::DataReaderQos calibration_reader_qos(Ownership o = Ownership::shared);
/// Recovered: RELIABLE, VOLATILE, KEEP_LAST 64 per group, ownership as health, no deadline
/// (its rate is the group's).
eprosima::fastdds::dds::DataWriterQos recovered_writer_qos(const OutputQos& q = {});
eprosima::fastdds::dds::DataReaderQos recovered_reader_qos(Ownership o = Ownership::shared);
/// fdi/standby: health's QoS with EXCLUSIVE ownership and the instance's strength, whatever
/// q.ownership says (the arbitration itself).
eprosima::fastdds::dds::DataWriterQos standby_writer_qos(const OutputQos& q);
eprosima::fastdds::dds::DataReaderQos standby_reader_qos();

/// ROS 2's default QoS profile (rclcpp's rmw_qos_profile_default), as ROS's diagnostic_updater
/// publishes /diagnostics with: RELIABLE, VOLATILE, KEEP_LAST 10, SHARED ownership (ROS 2 has
/// no other), no key.
eprosima::fastdds::dds::DataWriterQos ros2_default_writer_qos();
/// ROS 2's sensor-data QoS profile (rmw_qos_profile_sensor_data), as IMU drivers publish with:
/// BEST_EFFORT, VOLATILE, KEEP_LAST 5, SHARED ownership, no key.
eprosima::fastdds::dds::DataWriterQos ros2_sensor_data_writer_qos();
/// The service's rt/fdi/<group>/imu: the sensor-data profile's depth (VOLATILE, KEEP_LAST 5),
/// but RELIABLE offered, so that a subscriber with ROS 2's default profile (RELIABLE) matches as
/// well as a sensor-data one (BEST_EFFORT): a BEST_EFFORT writer matches BEST_EFFORT readers only.
eprosima::fastdds::dds::DataWriterQos ros2_imu_output_writer_qos();
/// rt/fdi/<group>/health and .../calibration (fdi_msgs): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1,
/// SHARED, no key (one topic per group), the late-joiner heartbeat of fdi/health: a ROS 2
/// subscriber asking for TRANSIENT_LOCAL gets the current state at once, a VOLATILE one (ROS 2's
/// default profile) at the service's republish when it joins.
eprosima::fastdds::dds::DataWriterQos ros2_state_writer_qos();

/// A reader of a ROS 2 IMU driver's topic: ROS 2's sensor-data profile (BEST_EFFORT, VOLATILE,
/// KEEP_LAST 5; it matches BEST_EFFORT and RELIABLE writers) or, `reliable`, the default one
/// (RELIABLE, VOLATILE, KEEP_LAST 10; it matches RELIABLE writers only). SHARED, no deadline.
eprosima::fastdds::dds::DataReaderQos ros2_imu_reader_qos(bool reliable);

/// Commands and their replies: RELIABLE, VOLATILE (a service started later does not act on
/// old commands), KEEP_LAST 4 per request id.
eprosima::fastdds::dds::DataWriterQos command_writer_qos();
eprosima::fastdds::dds::DataReaderQos command_reader_qos();

/// Loads the Fast DDS XML profiles (the file FASTRTPS_DEFAULT_PROFILES_FILE names, then
/// DEFAULT_FASTRTPS_PROFILES.xml in the working directory); throws std::invalid_argument naming
/// the file if it cannot be read or parsed. The mains call it before making the participant,
/// so that a bad profile is a configuration error (exit status 2); once loaded, it returns.
void load_profiles();
/// A participant on `domain`, from the XML profiles' default participant QoS if there are any,
/// named `name`, with a random participant id in 0-99 unless the profile fixes one or lists
/// initial peers (then Fast DDS's lowest free id, the one its peer probing expects); throws
/// std::runtime_error naming the domain on failure. With `security` enabled, the participant
/// uses DDS Security's builtin plugins with its files (PKI-DH, Access-Permissions,
/// AES-GCM-GMAC); `listener` gets the participant's discovery and authentication news only.
/// `lease_ms` > 0: the participant announces this lease (every quarter of it) instead of Fast
/// DDS's 20 s, unless the XML profile set another one.
eprosima::fastdds::dds::DomainParticipant* create_participant(
    int domain, const std::string& name, const config::SecurityConfig& security = {},
    eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr, long lease_ms = 0);
/// The Fast DDS properties that switch DDS Security on with these files (name, value).
std::vector<std::pair<std::string, std::string>> security_properties(const config::SecurityConfig& security);
/// Deletes everything the participant contains, then the participant (safe on nullptr).
void destroy_participant(eprosima::fastdds::dds::DomainParticipant* p);

/// The IDL enumerators' names: the core's names for the same values (checked by the unit tests).
const char* to_string(fdi::msg::GroupState s);
const char* to_string(fdi::msg::ChannelState s);
const char* to_string(fdi::msg::Quantity q);
const char* to_string(fdi::msg::FaultClass c);
const char* to_string(fdi::msg::CalibrationState s);
/// The version of the JSON the tools print (fdi-monitor --json, fdi-ctl --json): `"schema"`,
/// the first field of every object; raised when a field is renamed or removed.
inline constexpr int kJsonSchema = 1;
/// The IDL's enumerator names ("CLEAR_ISOLATION", "COMMAND_ACCEPTED", ...).
const char* to_string(fdi::msg::CommandKind k);
const char* to_string(fdi::msg::CommandResult r);

}  // namespace fdi::dds
