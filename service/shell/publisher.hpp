#pragma once
// The service's publisher (DDS): writes the engine's outputs as fdi/recovered, fdi/health and
// fdi/calibration.
#include <fastdds/dds/publisher/DataWriter.hpp>

#include "fdi/dds/domain.hpp"
#include "fdi/service/engine.hpp"
#include "fdi.h"
#include "ros2_msgs.h"

#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

namespace fdi::service {

class HealthPublisher {
 public:
  /// Makes the health, recovered and calibration writers on `domain`; groups come from the engine's config.
  HealthPublisher(dds::Domain& domain, const config::ServiceConfig& cfg);
  /// Writes every recovered estimate, health and calibration report of one engine step of the
  /// groups this instance `owns(gi)` (hot standby, output_ownership shared: only the owner
  /// writes; exclusive: every instance writes fdi/* and DDS arbitrates), and, shared, every
  /// health on fdi/standby (the arbitration); with `ros2.diagnostics`, the status on
  /// rt/diagnostics of each owned group whose health went out, and of each owned group whose
  /// last one is 1 s old; with `ros2.imu`, each recovered estimate of an owned gyro group on
  /// rt/fdi/<id>/imu (with a paired accelerometer group's estimate as its linear_acceleration);
  /// with `ros2.health` / `ros2.calibration`, each owned group's health and calibration on
  /// rt/fdi/<id>/health and .../calibration (fdi_msgs).
  template <class Owns>
  void publish(const EngineOutput& out, std::int64_t now_ns, Owns owns) {
    const std::function<bool(std::size_t)> o = [&](std::size_t gi) { return static_cast<bool>(owns(gi)); };
    write_native(out, o);
    if (diagnostics_writer_) write_diagnostics(out, now_ns, o);
    if (!imu_writers_.empty()) write_imu(out, o);
  }
  /// The writer of this instance's arbitration samples, fdi/standby (shared) or fdi/health
  /// (exclusive): hot standby tells this instance's samples from the others' by it.
  const eprosima::fastdds::dds::DataWriter* arbitration_writer() const {
    return standby_writer_ ? standby_writer_ : health_writer_;
  }
  /// Whether a reader of fdi/health (or of a group's rt/fdi/<id>/health) matched since the last
  /// call (a VOLATILE late joiner, as with default QoS, gets no stored health: the health is
  /// republished for it).
  bool health_reader_joined();

 private:
  void write_native(const EngineOutput& out, const std::function<bool(std::size_t)>& owns);
  void write_diagnostics(const EngineOutput& out, std::int64_t now_ns, const std::function<bool(std::size_t)>& owns);
  void write_imu(const EngineOutput& out, const std::function<bool(std::size_t)>& owns);

  const config::ServiceConfig& cfg_;
  dds::OutputQos qos_;  // the output writers' (ownership, strength, deadline)
  eprosima::fastdds::dds::DataWriter* health_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* recovered_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* calibration_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* standby_writer_ = nullptr;  // fdi/standby (shared outputs only)
  std::vector<std::int32_t> health_readers_total_;  // per health writer (fdi/health, then rt/fdi/<id>/health): readers ever matched, as last seen
  fdi::msg::Recovered rec_;  // reused: no allocation per epoch
  fdi::msg::Health health_;
  fdi::msg::Calibration calibration_;
  // rt/diagnostics (ros2.diagnostics): the last health of each group, when each last went out
  eprosima::fastdds::dds::DataWriter* diagnostics_writer_ = nullptr;
  std::vector<GroupHealth> last_health_;
  std::vector<bool> has_health_;
  std::vector<std::int64_t> diagnostics_sent_ns_;
  diagnostic_msgs::msg::dds_::DiagnosticArray_ diagnostics_;
  std::vector<eprosima::fastdds::dds::DataWriter*> imu_writers_;  // per group (ros2.imu; null: not a gyro group)
  sensor_msgs::msg::dds_::Imu_ imu_;
  // per accelerometer group: its latest estimates (a step can carry many epochs of each group:
  // a gyro estimate takes the one of its own instant)
  static constexpr std::size_t kAccelHistory = 64;
  std::vector<std::deque<RecoveredEstimate>> accel_history_;
  // rt/fdi/<id>/health and .../calibration (ros2.health, ros2.calibration): per group
  std::vector<eprosima::fastdds::dds::DataWriter*> ros2_health_writers_, ros2_calibration_writers_;
  fdi_msgs::msg::dds_::Health_ ros2_health_;
  fdi_msgs::msg::dds_::Calibration_ ros2_calibration_;
};

}  // namespace fdi::service
