#include "recorder.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fdi/dds/wire.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::monitor {

Recorder::Recorder(const std::string& path) : path_(path), writer_(path, fdi::mcap::McapWriter::Options{}) {}

std::uint16_t Recorder::channel(const char* dds_topic, const std::string& group, const char* type_name) {
  const auto key = std::make_pair(std::string(dds_topic), group);
  if (auto it = channels_.find(key); it != channels_.end()) return it->second;
  auto s = schemas_.find(type_name);
  if (s == schemas_.end()) s = schemas_.emplace(type_name, writer_.add_schema(type_name, "omgidl", fdi_idl_text())).first;
  const std::uint16_t id =
      writer_.add_channel(s->second, std::string(dds_topic) + "/" + group, "cdr", {{"dds_topic", dds_topic}, {"group_id", group}});
  channels_.emplace(key, id);
  return id;
}

template <class PubSubType, class T>
void Recorder::record(const char* dds_topic, const std::string& group, const char* type_name, const T& m, std::int64_t publish_ns,
                      std::int64_t rx_ns) {
  PubSubType type;
  T copy = m;  // (serialize takes a non-const pointer)
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) return;  // cannot happen for a sample that was deserialized
  const std::uint16_t ch = channel(dds_topic, group, type_name);
  const auto log_ns = static_cast<std::uint64_t>(rx_ns);
  writer_.write(ch, sequence_[ch]++, log_ns, publish_ns > 0 ? static_cast<std::uint64_t>(publish_ns) : log_ns, payload.data,
                payload.length);
}

void Recorder::health(const fdi::msg::Health& m, std::int64_t rx_ns) {
  record<fdi::msg::HealthPubSubType>(fdi::dds::kHealthTopic, m.group_id().to_string(), "fdi::msg::Health", m, m.timestamp_ns(), rx_ns);
}
void Recorder::recovered(const fdi::msg::Recovered& m, std::int64_t rx_ns) {
  record<fdi::msg::RecoveredPubSubType>(fdi::dds::kRecoveredTopic, m.group_id().to_string(), "fdi::msg::Recovered", m, m.timestamp_ns(),
                                        rx_ns);
}
void Recorder::calibration(const fdi::msg::Calibration& m, std::int64_t rx_ns) {
  record<fdi::msg::CalibrationPubSubType>(fdi::dds::kCalibrationTopic, m.group_id().to_string(), "fdi::msg::Calibration", m,
                                          m.timestamp_ns(), rx_ns);
}
void Recorder::sample(const fdi::msg::Sample& m, std::int64_t rx_ns) {
  record<fdi::msg::SamplePubSubType>(fdi::dds::kSampleTopic, m.group_id().to_string(), "fdi::msg::Sample", m, m.timestamp_ns(), rx_ns);
}
void Recorder::unit_sample(const fdi::msg::UnitSample& m, std::int64_t rx_ns) {
  record<fdi::msg::UnitSamplePubSubType>(fdi::dds::kUnitSampleTopic, m.group_id().to_string(), "fdi::msg::UnitSample", m,
                                         m.timestamp_ns(), rx_ns);
}

}  // namespace fdi::monitor
