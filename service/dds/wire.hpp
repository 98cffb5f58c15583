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
inline constexpr const char* kCommandTopic = "fdi/command";
inline constexpr const char* kCommandReplyTopic = "fdi/command_reply";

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
/// Health: RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1 per group: a late joiner gets the state at once.
eprosima::fastdds::dds::DataWriterQos health_writer_qos();
eprosima::fastdds::dds::DataReaderQos health_reader_qos();
/// Calibration: as health (the current estimates, at once for a late joiner).
eprosima::fastdds::dds::DataWriterQos calibration_writer_qos();
eprosima::fastdds::dds::DataReaderQos calibration_reader_qos();
/// Recovered: RELIABLE, VOLATILE, KEEP_LAST 64 per group.
eprosima::fastdds::dds::DataWriterQos recovered_writer_qos();
eprosima::fastdds::dds::DataReaderQos recovered_reader_qos();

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
eprosima::fastdds::dds::DomainParticipant* create_participant(
    int domain, const std::string& name, const config::SecurityConfig& security = {},
    eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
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

}  // namespace fdi::dds
