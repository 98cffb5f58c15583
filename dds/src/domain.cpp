#include "fdi/dds/domain.hpp"

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/security/accesscontrol/ParticipantSecurityAttributes.h>

#include <sstream>
#include <stdexcept>

#include "fdiPubSubTypes.h"
#include "ros2_msgsPubSubTypes.h"
#include "fdi/dds/guarded_type.hpp"  // deserialize() never throws (tests/fuzz)
#include "fdi/dds/group_filter.hpp"

namespace fdi::dds {

using namespace eprosima::fastdds::dds;

namespace {
template <class T>
T* required(T* entity, const char* what) {
  if (!entity) throw std::runtime_error(std::string("cannot create the DDS ") + what);
  return entity;
}
}  // namespace

namespace {
std::string prefix_text(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}
}  // namespace

std::string PeerDirectory::subject_of(const InstanceHandle_t& publication_handle) const {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, publication_handle);
  std::lock_guard<std::mutex> lock(mu_);
  auto it = subjects_.find(prefix_text(guid.guidPrefix));
  return it == subjects_.end() ? std::string() : it->second;
}

std::string PeerDirectory::name_of(const InstanceHandle_t& publication_handle) const {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, publication_handle);
  std::lock_guard<std::mutex> lock(mu_);
  auto it = names_.find(prefix_text(guid.guidPrefix));
  return it == names_.end() ? std::string() : it->second;
}

std::uint64_t PeerDirectory::refused() const {
  std::lock_guard<std::mutex> lock(mu_);
  return refused_;
}

void PeerDirectory::on_participant_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const std::string prefix = prefix_text(info.info.m_guid.guidPrefix);
  std::lock_guard<std::mutex> lock(mu_);
  if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
    subjects_.erase(prefix);
    names_.erase(prefix);
    return;
  }
  names_[prefix] = info.info.m_participantName.to_string();
  for (const auto& p : info.info.identity_token_.properties())
    if (p.name() == "dds.cert.sn") subjects_[prefix] = p.value();
}

void PeerDirectory::onParticipantAuthentication(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
  std::lock_guard<std::mutex> lock(mu_);
  ++refused_;
}

Domain::Domain(int domain, const std::string& participant_name, const config::SecurityConfig& security, long lease_ms)
    : domain_(domain), secured_(security.enabled()) {
  participant_ = create_participant(domain, participant_name, security, &peers_, lease_ms);
  try {
    sample_type_ = TypeSupport(new Guarded<fdi::msg::SamplePubSubType>(&undecodable_samples_));
    unit_sample_type_ = TypeSupport(new Guarded<fdi::msg::UnitSamplePubSubType>(&undecodable_samples_));
    health_type_ = TypeSupport(new Guarded<fdi::msg::HealthPubSubType>());
    recovered_type_ = TypeSupport(new Guarded<fdi::msg::RecoveredPubSubType>());
    calibration_type_ = TypeSupport(new Guarded<fdi::msg::CalibrationPubSubType>());
    command_type_ = TypeSupport(new Guarded<fdi::msg::CommandPubSubType>());
    command_reply_type_ = TypeSupport(new Guarded<fdi::msg::CommandReplyPubSubType>());
    for (TypeSupport* t : {&sample_type_, &unit_sample_type_, &health_type_, &recovered_type_, &calibration_type_, &command_type_,
                           &command_reply_type_})
      if (t->register_type(participant_) != ReturnCode_t::RETCODE_OK) throw std::runtime_error("cannot register the DDS types");
    auto topic = [&](const char* name, const TypeSupport& type) {
      return required(participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT), (std::string("topic ") + name).c_str());
    };
    sample_topic_ = topic(kSampleTopic, sample_type_);
    unit_sample_topic_ = topic(kUnitSampleTopic, unit_sample_type_);
    health_topic_ = topic(kHealthTopic, health_type_);
    recovered_topic_ = topic(kRecoveredTopic, recovered_type_);
    calibration_topic_ = topic(kCalibrationTopic, calibration_type_);
    command_topic_ = topic(kCommandTopic, command_type_);
    command_reply_topic_ = topic(kCommandReplyTopic, command_reply_type_);
    publisher_ = required(participant_->create_publisher(PUBLISHER_QOS_DEFAULT), "publisher");
    subscriber_ = required(participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT), "subscriber");
  } catch (...) {
    destroy_participant(participant_);
    throw;
  }
}

Domain::~Domain() { destroy_participant(participant_); }

void Domain::retire(std::initializer_list<DataReader*> readers, std::initializer_list<DataWriter*> writers) {
  for (DataReader* r : readers)
    if (r) r->set_listener(nullptr);
  for (DataWriter* w : writers)
    if (w) w->set_listener(nullptr);
  // Fast DDS 2.9.1's get_subscriber()/get_publisher() are const only; they are the Domain's own
  for (DataReader* r : readers)
    if (r) const_cast<Subscriber*>(r->get_subscriber())->delete_datareader(r);
  for (DataWriter* w : writers)
    if (w) const_cast<Publisher*>(w->get_publisher())->delete_datawriter(w);
}

long Domain::announced_lease_ms() const {
  const auto& d = participant_->get_qos().wire_protocol().builtin.discovery_config.leaseDuration;
  return static_cast<long>(d.seconds) * 1000 + static_cast<long>(d.nanosec / 1'000'000);
}

int Domain::requested_participant_id() const { return participant_->get_qos().wire_protocol().participant_id; }

TopicDescription* Domain::sample_source(Topic* topic, const std::vector<std::string>& only_groups) {
  if (only_groups.empty()) return topic;
  return make_group_filtered_topic(*participant_, topic, topic->get_name() + "|groups" + std::to_string(++filtered_topics_), only_groups);
}

DataReader* Domain::make_sample_reader(const SampleQos& q, DataReaderListener* listener, const StatusMask& mask,
                                       const std::vector<std::string>& only_groups) {
  return required(subscriber_->create_datareader(sample_source(sample_topic_, only_groups), sample_reader_qos(q), listener, mask),
                  "sample reader");
}
DataWriter* Domain::make_sample_writer(const SampleQos& q, DataWriterListener* listener, const StatusMask& mask) {
  return required(publisher_->create_datawriter(sample_topic_, sample_writer_qos(q), listener, mask), "sample writer");
}
DataReader* Domain::make_unit_sample_reader(const SampleQos& q, DataReaderListener* listener, const StatusMask& mask,
                                            const std::vector<std::string>& only_groups) {
  return required(subscriber_->create_datareader(sample_source(unit_sample_topic_, only_groups), sample_reader_qos(q), listener, mask),
                  "unit sample reader");
}
DataWriter* Domain::make_unit_sample_writer(const SampleQos& q, DataWriterListener* listener, const StatusMask& mask) {
  return required(publisher_->create_datawriter(unit_sample_topic_, sample_writer_qos(q), listener, mask), "unit sample writer");
}
DataReader* Domain::make_health_reader(DataReaderListener* listener, const StatusMask& mask, Ownership ownership) {
  return required(subscriber_->create_datareader(health_topic_, health_reader_qos(ownership), listener, mask), "health reader");
}
DataWriter* Domain::make_health_writer(const OutputQos& q) {
  return required(publisher_->create_datawriter(health_topic_, health_writer_qos(q)), "health writer");
}
DataReader* Domain::make_recovered_reader(DataReaderListener* listener, const StatusMask& mask, Ownership ownership) {
  return required(subscriber_->create_datareader(recovered_topic_, recovered_reader_qos(ownership), listener, mask), "recovered reader");
}
DataWriter* Domain::make_recovered_writer(const OutputQos& q) {
  return required(publisher_->create_datawriter(recovered_topic_, recovered_writer_qos(q)), "recovered writer");
}

DataReader* Domain::make_calibration_reader(DataReaderListener* listener, const StatusMask& mask, Ownership ownership) {
  return required(subscriber_->create_datareader(calibration_topic_, calibration_reader_qos(ownership), listener, mask), "calibration reader");
}
DataWriter* Domain::make_calibration_writer(const OutputQos& q) {
  return required(publisher_->create_datawriter(calibration_topic_, calibration_writer_qos(q)), "calibration writer");
}

Topic* Domain::standby_topic() {
  if (!standby_topic_)
    standby_topic_ = required(participant_->create_topic(kStandbyTopic, health_type_.get_type_name(), TOPIC_QOS_DEFAULT),
                              "topic fdi/standby");
  return standby_topic_;
}
DataWriter* Domain::make_standby_writer(const OutputQos& q) {
  return required(publisher_->create_datawriter(standby_topic(), standby_writer_qos(q)), "standby writer");
}
DataReader* Domain::make_standby_reader() {
  return required(subscriber_->create_datareader(standby_topic(), standby_reader_qos()), "standby reader");
}

namespace {
/// Registers `type` (a Guarded<PubSubType>(args...)) on the first call, then makes a topic of it
/// named `name`: the ROS 2 types, registered only by a participant that uses them.
template <class PubSubType, class... Args>
Topic* ros2_topic_of(DomainParticipant* participant, TypeSupport& type, const std::string& name, Args... args) {
  if (!type) {
    type = TypeSupport(new Guarded<PubSubType>(args...));
    if (type.register_type(participant) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register the DDS type " + type.get_type_name());
  }
  return required(participant->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT), ("topic " + name).c_str());
}
}  // namespace

DataWriter* Domain::make_diagnostics_writer() {
  if (!diagnostics_topic_)
    diagnostics_topic_ = ros2_topic_of<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(participant_, diagnostics_type_, kDiagnosticsTopic);
  return required(publisher_->create_datawriter(diagnostics_topic_, ros2_default_writer_qos()), "diagnostics writer");
}

Topic* Domain::ros2_imu_topic_named(const std::string& dds_name) {
  return ros2_topic_of<sensor_msgs::msg::dds_::Imu_PubSubType>(participant_, ros2_imu_type_, dds_name, &undecodable_samples_);
}

DataReader* Domain::make_ros2_imu_reader(const std::string& ros2_topic, bool reliable, DataReaderListener* listener,
                                         const StatusMask& mask) {
  const std::string name = ros2_dds_topic(ros2_topic);
  return required(subscriber_->create_datareader(ros2_imu_topic_named(name), ros2_imu_reader_qos(reliable), listener, mask),
                  ("reader of " + name).c_str());
}

DataWriter* Domain::make_ros2_imu_writer(const std::string& group_id) {
  const std::string name = ros2_imu_topic(group_id);
  return required(publisher_->create_datawriter(ros2_imu_topic_named(name), ros2_imu_output_writer_qos()), ("writer of " + name).c_str());
}

DataWriter* Domain::make_ros2_health_writer(const std::string& group_id) {
  const std::string name = ros2_health_topic(group_id);
  return required(publisher_->create_datawriter(ros2_topic_of<fdi_msgs::msg::dds_::Health_PubSubType>(participant_, ros2_health_type_, name),
                                                ros2_state_writer_qos()),
                  ("writer of " + name).c_str());
}

DataWriter* Domain::make_ros2_calibration_writer(const std::string& group_id) {
  const std::string name = ros2_calibration_topic(group_id);
  return required(publisher_->create_datawriter(
                      ros2_topic_of<fdi_msgs::msg::dds_::Calibration_PubSubType>(participant_, ros2_calibration_type_, name),
                      ros2_state_writer_qos()),
                  ("writer of " + name).c_str());
}

DataWriter* Domain::make_ros2_imu_writer_on(const std::string& ros2_topic, bool reliable, DataWriterListener* listener,
                                            const StatusMask& mask) {
  const std::string name = ros2_dds_topic(ros2_topic);
  return required(publisher_->create_datawriter(ros2_imu_topic_named(name), reliable ? ros2_default_writer_qos() : ros2_sensor_data_writer_qos(),
                                                listener, mask),
                  ("writer of " + name).c_str());
}

DataReader* Domain::make_command_reader(DataReaderListener* listener, const StatusMask& mask) {
  return required(subscriber_->create_datareader(command_topic_, command_reader_qos(), listener, mask), "command reader");
}
DataWriter* Domain::make_command_writer() {
  return required(publisher_->create_datawriter(command_topic_, command_writer_qos()), "command writer");
}
DataReader* Domain::make_command_reply_reader(DataReaderListener* listener, const StatusMask& mask) {
  return required(subscriber_->create_datareader(command_reply_topic_, command_reader_qos(), listener, mask), "command reply reader");
}
DataWriter* Domain::make_command_reply_writer() {
  return required(publisher_->create_datawriter(command_reply_topic_, command_writer_qos()), "command reply writer");
}

}  // namespace fdi::dds
