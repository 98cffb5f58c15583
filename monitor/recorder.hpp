#pragma once
// fdi-monitor --record FILE.mcap: everything the monitor receives, as MCAP (fdi/mcap/mcap_writer.hpp) that
// Foxglove Studio, PlotJuggler and the ROS 2 tools open. One channel per DDS topic and group,
// topic "<dds topic>/<group id>" (e.g. "fdi/health/gyro"; metadata dds_topic and group_id); the
// schema is the IDL itself (encoding "omgidl", idl/fdi.idl, named by the type: "fdi::msg::Health");
// each message is the sample's CDR as on the wire (encapsulation header first, message encoding
// "cdr"); log_time when the monitor received it, publish_time the sample's own timestamp.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "fdi.h"
#include "fdi/mcap/mcap_writer.hpp"

namespace fdi::monitor {

/// The text of idl/fdi.idl, embedded at build time: the recordings' schema.
const std::string& fdi_idl_text();

class Recorder {
 public:
  /// Creates `path` (std::runtime_error naming it when it cannot).
  explicit Recorder(const std::string& path);
  void health(const fdi::msg::Health& m, std::int64_t rx_ns);
  void recovered(const fdi::msg::Recovered& m, std::int64_t rx_ns);
  void calibration(const fdi::msg::Calibration& m, std::int64_t rx_ns);
  void sample(const fdi::msg::Sample& m, std::int64_t rx_ns);
  void unit_sample(const fdi::msg::UnitSample& m, std::int64_t rx_ns);
  /// Writes the summary and the footer (also done by the destructor).
  void close() { writer_.close(); }
  std::uint64_t messages() const { return writer_.messages(); }
  const std::string& path() const { return path_; }

 private:
  /// The channel of (dds_topic, group), made on its first message (with the type's schema).
  std::uint16_t channel(const char* dds_topic, const std::string& group, const char* type_name);
  template <class PubSubType, class T>
  void record(const char* dds_topic, const std::string& group, const char* type_name, const T& m, std::int64_t publish_ns,
              std::int64_t rx_ns);

  std::string path_;
  fdi::mcap::McapWriter writer_;
  std::map<std::string, std::uint16_t> schemas_;  // by type name
  std::map<std::pair<std::string, std::string>, std::uint16_t> channels_;  // (dds topic, group)
  std::map<std::uint16_t, std::uint32_t> sequence_;  // per channel: the next message's
};

}  // namespace fdi::monitor
