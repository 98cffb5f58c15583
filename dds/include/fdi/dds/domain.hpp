#pragma once
// The DDS entities every tool starts from, written once: a participant with the FDI types
// registered and their topics made, and one helper per reader/writer kind with the QoS of
// docs/wire-contract.md. fdi-service, fdi-sim, fdi-monitor and fdi-bench-dds use it.
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "fdi/dds/wire.hpp"

namespace fdi::dds {

/// Who the remote participants are: the subject name of each authenticated participant's
/// identity certificate (its PKI-DH identity token's dds.cert.sn), by GUID prefix, as discovery
/// reports them; and the participants the access control refused, logged. Thread-safe.
class PeerDirectory : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// The subject name of the participant that wrote with this publication handle (a writer's
  /// GUID); "" when it is not known (not discovered, or the domain is not secured).
  std::string subject_of(const eprosima::fastdds::dds::InstanceHandle_t& publication_handle) const;
  /// The participant name of the writer with this publication handle (a service's is its
  /// config's `name`); "" when not discovered. Not authenticated: a label, not an identity.
  std::string name_of(const eprosima::fastdds::dds::InstanceHandle_t& publication_handle) const;
  /// Participants whose authentication failed or whose permissions refused them, since start.
  std::uint64_t refused() const;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  // (Fast DDS 2.9 spells this one in camelCase)
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::string> subjects_;  // GUID prefix (text) -> subject name
  std::map<std::string, std::string> names_;     // GUID prefix (text) -> participant name
  std::uint64_t refused_ = 0;
};

/// A participant on one domain with fdi/sample, fdi/unit_sample, fdi/health, fdi/recovered,
/// fdi/calibration, fdi/command and fdi/command_reply ready, and one publisher and one
/// subscriber; secured by DDS Security when `security` is enabled. The destructor deletes
/// everything it contains (readers and writers made by the helpers below included). Throws
/// std::runtime_error on failure.
class Domain {
 public:
  /// `lease_ms`: see create_participant (fdi-service announces kServiceParticipantLeaseMs).
  Domain(int domain, const std::string& participant_name, const config::SecurityConfig& security = {}, long lease_ms = 0);
  ~Domain();
  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;

  int id() const { return domain_; }
  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  /// The participant id asked for (-1: Fast DDS's lowest free one), for the start-up log line.
  int requested_participant_id() const;
  bool secured() const { return secured_; }
  /// fdi/sample and fdi/unit_sample payloads received that did not decode (dropped), since start.
  std::uint64_t undecodable_samples() const { return undecodable_samples_.load(); }
  /// The participant lease this participant announces (ms; its peers drop it after that much
  /// silence): lease_ms, or the XML profile's, or Fast DDS's 20 s.
  long announced_lease_ms() const;
  /// Who wrote a sample: see PeerDirectory::subject_of.
  std::string subject_of(const eprosima::fastdds::dds::InstanceHandle_t& publication_handle) const {
    return peers_.subject_of(publication_handle);
  }
  const PeerDirectory& peers() const { return peers_; }
  /// Who wrote a sample, by participant name: see PeerDirectory::name_of.
  std::string name_of(const eprosima::fastdds::dds::InstanceHandle_t& publication_handle) const {
    return peers_.name_of(publication_handle);
  }

  /// The one teardown rule for readers and writers whose listener is their owner (or lives in
  /// it): called from the owner's destructor, before the Domain goes. Every listener is switched
  /// off first, then each entity is deleted: set_listener(nullptr) alone does not wait for a
  /// callback already under way (it would run into the owner's destroyed members: ThreadSanitizer
  /// saw one), delete_datareader/delete_datawriter does, and stops the entity's timers (deadline,
  /// liveliness). Null pointers are skipped.
  static void retire(std::initializer_list<eprosima::fastdds::dds::DataReader*> readers,
                     std::initializer_list<eprosima::fastdds::dds::DataWriter*> writers = {});

  /// Readers and writers with the contract's QoS; each throws std::runtime_error naming it.
  /// The listener, if any, must outlive the entity or be retired (retire()) before it goes.
  /// only_groups (sample readers): receive only these groups' samples, through a content
  /// filter (group_filter.hpp); empty: every group.
  eprosima::fastdds::dds::DataReader* make_sample_reader(
      const SampleQos& q, eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all(),
      const std::vector<std::string>& only_groups = {});
  eprosima::fastdds::dds::DataWriter* make_sample_writer(
      const SampleQos& q, eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());
  /// fdi/unit_sample: the same QoS as fdi/sample.
  eprosima::fastdds::dds::DataReader* make_unit_sample_reader(
      const SampleQos& q, eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all(),
      const std::vector<std::string>& only_groups = {});
  eprosima::fastdds::dds::DataWriter* make_unit_sample_writer(
      const SampleQos& q, eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());
  eprosima::fastdds::dds::DataReader* make_health_reader(
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all(),
      Ownership ownership = Ownership::shared);
  eprosima::fastdds::dds::DataWriter* make_health_writer(const OutputQos& q = {});
  eprosima::fastdds::dds::DataReader* make_recovered_reader(
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all(),
      Ownership ownership = Ownership::shared);
  eprosima::fastdds::dds::DataWriter* make_recovered_writer(const OutputQos& q = {});
  eprosima::fastdds::dds::DataReader* make_calibration_reader(
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all(),
      Ownership ownership = Ownership::shared);
  eprosima::fastdds::dds::DataWriter* make_calibration_writer(const OutputQos& q = {});
  /// fdi/standby (hot standby's arbitration, wire.hpp); its topic is made on the first call (a
  /// tool's identity need not be allowed it).
  eprosima::fastdds::dds::DataWriter* make_standby_writer(const OutputQos& q);
  eprosima::fastdds::dds::DataReader* make_standby_reader();
  /// fdi/command and fdi/command_reply (command_*_qos).
  eprosima::fastdds::dds::DataReader* make_command_reader(
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());
  eprosima::fastdds::dds::DataWriter* make_command_writer();
  eprosima::fastdds::dds::DataReader* make_command_reply_reader(
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());
  eprosima::fastdds::dds::DataWriter* make_command_reply_writer();
  /// rt/diagnostics (ROS 2's /diagnostics, ROS 2's default QoS); its type and topic are made on
  /// the first call only (a participant that writes no ROS 2 message registers no ROS 2 type).
  eprosima::fastdds::dds::DataWriter* make_diagnostics_writer();
  /// A group's rt/fdi/<group id>/imu (sensor_msgs/msg/Imu, ros2_imu_output_writer_qos: any ROS 2
  /// subscriber's profile matches); the type is registered on the first call.
  eprosima::fastdds::dds::DataWriter* make_ros2_imu_writer(const std::string& group_id);
  /// A group's rt/fdi/<group id>/health and rt/fdi/<group id>/calibration (fdi_msgs/msg/Health
  /// and Calibration, ros2_state_writer_qos); the types are registered on the first call.
  eprosima::fastdds::dds::DataWriter* make_ros2_health_writer(const std::string& group_id);
  eprosima::fastdds::dds::DataWriter* make_ros2_calibration_writer(const std::string& group_id);
  /// A writer of sensor_msgs/msg/Imu on `ros2_topic` ("/imu1/data": DDS topic rt/imu1/data), as
  /// a ROS 2 IMU driver writes it: the sensor-data profile, or ROS 2's default one (`reliable`).
  eprosima::fastdds::dds::DataWriter* make_ros2_imu_writer_on(
      const std::string& ros2_topic, bool reliable, eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());
  /// A reader of a ROS 2 IMU driver's sensor_msgs/msg/Imu on `ros2_topic` ("/imu1/data": DDS
  /// topic rt/imu1/data), ros2_imu_reader_qos(reliable); the type is registered on the first call.
  eprosima::fastdds::dds::DataReader* make_ros2_imu_reader(
      const std::string& ros2_topic, bool reliable, eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());

 private:
  /// `topic` itself, or a content-filtered topic of it passing only these groups.
  eprosima::fastdds::dds::TopicDescription* sample_source(eprosima::fastdds::dds::Topic* topic, const std::vector<std::string>& only_groups);
  int filtered_topics_ = 0;  // names the content-filtered topics apart
  int domain_;
  bool secured_ = false;
  PeerDirectory peers_;  // before the participant: its listener
  std::atomic<std::uint64_t> undecodable_samples_{0};  // before the types that count into it
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::TypeSupport sample_type_, unit_sample_type_, health_type_, recovered_type_, calibration_type_,
      command_type_, command_reply_type_;
  eprosima::fastdds::dds::Topic* sample_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* unit_sample_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* health_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* recovered_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* calibration_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* command_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* command_reply_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* standby_topic_ = nullptr;  // made by standby_topic()
  eprosima::fastdds::dds::Topic* standby_topic();
  eprosima::fastdds::dds::TypeSupport diagnostics_type_;
  eprosima::fastdds::dds::Topic* diagnostics_topic_ = nullptr;  // made by make_diagnostics_writer()
  eprosima::fastdds::dds::TypeSupport ros2_imu_type_;            // registered by ros2_imu_topic_named()
  eprosima::fastdds::dds::TypeSupport ros2_health_type_, ros2_calibration_type_;  // by make_ros2_*_writer()
  /// A sensor_msgs/msg/Imu topic of this DDS name (the type registered on the first call).
  eprosima::fastdds::dds::Topic* ros2_imu_topic_named(const std::string& dds_name);
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

}  // namespace fdi::dds
