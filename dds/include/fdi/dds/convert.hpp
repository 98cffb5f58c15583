#pragma once
// Conversions between the core's types and the IDL's: what the service (and the simulator)
// put on the wire. The one part of service/dds that sees the FDI libraries.
#include <cstdint>
#include <array>
#include <string>

#include "fdi.h"
#include "ros2_msgs.h"
#include "fdi/config/wire_group.hpp"
#include "fdi/model/calibration.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/runtime/group_monitor.hpp"

namespace fdi::dds {

fdi::msg::Quantity to_msg(config::Quantity q);
fdi::msg::GroupState to_msg(GroupState s);
fdi::msg::ChannelState to_msg(ChannelState s);

/// What a service counts for all its groups at once, as health's `rejected` reports it.
struct ServiceWideCounts {
  std::uint64_t unknown_group = 0;  // samples for group ids this service does not run
  std::uint64_t queue_overrun = 0;  // samples dropped by the bounded queue
  std::uint64_t undecodable = 0;    // payloads that did not decode
};
/// Fills a whole Health message (every field) from the core's report and the service-wide
/// counts (timestamp: the wall clock now).
void fill_health(fdi::msg::Health& m, const std::string& group_id, config::Quantity q, const GroupHealth& h,
                 const ServiceWideCounts& counts, std::uint64_t seq);
/// Fills a Calibration message from a strategy's report (timestamp: the wall clock now); entries
/// past the IDL's bound (256) are left out.
void fill_calibration(fdi::msg::Calibration& m, const std::string& group_id, const CalibrationReport& r);
/// Fills a Recovered message from the core's estimate (timestamp and latency: the wall clock now).
void fill_recovered(fdi::msg::Recovered& m, const std::string& group_id, config::Quantity q, const RecoveredEstimate& e);

/// ROS 2 diagnostic levels (diagnostic_msgs/DiagnosticStatus): OK for NOMINAL, WARN for
/// FAULT_DETECTED and DEGRADED, ERROR for ISOLATED, STALE for STALE.
std::uint8_t diagnostic_level(GroupState s);
/// One group's status on rt/diagnostics: name `fdi/<group id>`, hardware_id the group id,
/// message the state and the isolated channels by unit and axis ("ISOLATED: imu2 y") or sensor
/// number ("STALE, isolated: sensor 3" in another state), key-values state, statistic, threshold, strategy, isolated_channels, owner (the
/// instance that writes it: only the owner of a group does).
void fill_diagnostic_status(diagnostic_msgs::msg::dds_::DiagnosticStatus_& s, const std::string& group_id, const GroupModel& g,
                            const GroupHealth& h, const std::string& owner);
/// The array's header: stamp the wall clock now, frame_id "".
void stamp_diagnostics(diagnostic_msgs::msg::dds_::DiagnosticArray_& a);
/// A gyro group's recovered rate as sensor_msgs/msg/Imu (REP 145): header.stamp the instant
/// the estimate is for (its epoch: the newest sample's time, source_timestamp_ns, less the
/// filters' delay of input_epoch - epoch samples at rate_hz), frame_id `frame_id`; angular_velocity in rad/s with
/// its covariance (rad/s)^2 from the estimate's (row-major; [0] = -1 when none is known yet);
/// no orientation and no linear acceleration (their covariances' [0] = -1).
void fill_ros2_imu(sensor_msgs::msg::dds_::Imu_& m, const RecoveredEstimate& e, const std::string& frame_id, double rate_hz);
/// The instant an estimate is for [ns since the Unix epoch]: its newest sample's time less the
/// filters' delay (input_epoch - epoch samples at rate_hz); 0 when it has no sample time.
std::int64_t estimate_instant_ns(const RecoveredEstimate& e, double rate_hz);
/// An accelerometer group's estimate `a` (m/s^2, rate_hz) as m's linear_acceleration with its
/// covariance (m/s^2)^2, when it is for the instant of m's header.stamp within 2 of its periods
/// (the paired group's latest estimate may lag the gyros' by an epoch or lead it); else m keeps
/// no linear acceleration (covariance [0] = -1).
void fill_ros2_imu_linear_acceleration(sensor_msgs::msg::dds_::Imu_& m, const RecoveredEstimate& a, double rate_hz);
/// A group's health as fdi_msgs/msg/Health (rt/fdi/<group id>/health): the native message's
/// fields as fill_health filled them, the enumerations as their fdi_msgs constants (the same
/// numbers), the channels' names beside their numbers ("imu2 y", channel_label), header.stamp
/// the native timestamp, frame_id the group id, `owner` the writing instance.
void fill_ros2_health(fdi_msgs::msg::dds_::Health_& m, const fdi::msg::Health& h, const GroupModel& g, const std::string& owner);
/// A group's calibration as fdi_msgs/msg/Calibration (rt/fdi/<group id>/calibration), from the
/// native message as fill_calibration filled it.
void fill_ros2_calibration(fdi_msgs::msg::dds_::Calibration_& m, const fdi::msg::Calibration& c, const std::string& owner);
/// ROS 2's time as ns since the Unix epoch (builtin_interfaces/Time: sec, nanosec).
std::int64_t ros_time_ns(const builtin_interfaces::msg::dds_::Time_& t);
/// What a ROS 2 IMU driver's message gives a unit of a group: the angular velocity in deg/s
/// (angular_rate) or the linear acceleration in m/s^2 (specific_force), in the unit's frame.
std::array<double, 3> unit_values_of(const sensor_msgs::msg::dds_::Imu_& m, bool angular_rate);
/// Whether the message gives that field: REP 145 marks one it does not give with its
/// covariance's [0] = -1 (an IMU without accelerometers, or a driver splitting gyro and
/// accelerometer samples into messages of their own); such a field feeds no group.
inline bool gives(const sensor_msgs::msg::dds_::Imu_& m, bool angular_rate) {
  return (angular_rate ? m.angular_velocity_covariance()[0] : m.linear_acceleration_covariance()[0]) != -1.0;
}

}  // namespace fdi::dds
