#include "fdi/dds/convert.hpp"

#include <algorithm>
#include <cstdio>

#include "fdi/dds/wire.hpp"
#include "fdi/model/units.hpp"

namespace fdi::dds {

// The core's reason bits are the IDL's REASON_* constants.
static_assert(fdi::msg::REASON_TIMEOUT == reason::timeout && fdi::msg::REASON_DEADLINE_MISSED == reason::lost_timeout &&
              fdi::msg::REASON_NOT_ALIVE == reason::writer_gone && fdi::msg::REASON_NAN == reason::nan &&
              fdi::msg::REASON_INF == reason::inf && fdi::msg::REASON_OUT_OF_RANGE == reason::out_of_range &&
              fdi::msg::REASON_DUPLICATE == reason::duplicate && fdi::msg::REASON_OUT_OF_ORDER == reason::out_of_order &&
              fdi::msg::REASON_ACCUSED == reason::accused && fdi::msg::REASON_ISOLATED == reason::isolated &&
              fdi::msg::REASON_HELPER_FAULT == reason::helper_fault && fdi::msg::REASON_WARMING_UP == reason::warming_up &&
              fdi::msg::REASON_CONFLICTING_SOURCES == reason::conflicting_sources);

fdi::msg::Quantity to_msg(config::Quantity q) {
  return q == config::Quantity::angular_rate ? fdi::msg::ANGULAR_RATE_DEG_S : fdi::msg::SPECIFIC_FORCE_M_S2;
}

fdi::msg::GroupState to_msg(GroupState s) { return static_cast<fdi::msg::GroupState>(s); }
fdi::msg::ChannelState to_msg(ChannelState s) { return static_cast<fdi::msg::ChannelState>(s); }

// The IDL's enumerators are the core's, in the same order (checked at build time).
static_assert(fdi::msg::NOMINAL == static_cast<int>(GroupState::nominal) &&
              fdi::msg::FAULT_DETECTED == static_cast<int>(GroupState::fault_detected) &&
              fdi::msg::ISOLATED == static_cast<int>(GroupState::isolated) &&
              fdi::msg::DEGRADED == static_cast<int>(GroupState::degraded) &&
              fdi::msg::STALE == static_cast<int>(GroupState::stale));
static_assert(fdi::msg::CHANNEL_OK == static_cast<int>(ChannelState::ok) &&
              fdi::msg::CHANNEL_SUSPECT == static_cast<int>(ChannelState::suspect) &&
              fdi::msg::CHANNEL_ISOLATED == static_cast<int>(ChannelState::isolated) &&
              fdi::msg::CHANNEL_STALE == static_cast<int>(ChannelState::stale));
static_assert(fdi::msg::FAULT_NONE == static_cast<int>(FaultClass::none) &&
              fdi::msg::FAULT_STEP == static_cast<int>(FaultClass::step) &&
              fdi::msg::FAULT_RAMP == static_cast<int>(FaultClass::ramp) &&
              fdi::msg::FAULT_STUCK == static_cast<int>(FaultClass::stuck) &&
              fdi::msg::FAULT_SPIKE == static_cast<int>(FaultClass::spike) &&
              fdi::msg::FAULT_NOISE_INCREASE == static_cast<int>(FaultClass::noise_increase));

static_assert(fdi::msg::CALIBRATION_NONE == static_cast<int>(CalibrationState::none) &&
              fdi::msg::CALIBRATING == static_cast<int>(CalibrationState::calibrating) &&
              fdi::msg::TRACKING == static_cast<int>(CalibrationState::tracking) &&
              fdi::msg::FROZEN == static_cast<int>(CalibrationState::frozen));

void fill_health(fdi::msg::Health& m, const std::string& group_id, config::Quantity q, const GroupHealth& h,
                 const ServiceWideCounts& counts, std::uint64_t seq) {
  m.group_id(group_id);
  m.message_seq(seq);
  m.timestamp_ns(wall_ns());
  m.state(to_msg(h.state));
  m.quantity(to_msg(q));
  m.statistic(h.statistic);
  m.threshold(h.threshold);
  m.can_detect(h.can_detect);
  m.isolated_channel(static_cast<std::int16_t>(h.isolated_channel));
  std::vector<std::uint16_t> iso;
  for (int c : h.isolated_channels) iso.push_back(static_cast<std::uint16_t>(c));
  m.isolated_channels(iso);
  m.isolation_delay_s(h.isolation_delay_s);
  m.detection_epoch(h.detection_epoch);
  m.last_epoch(h.last_epoch);
  m.strategy(h.strategy.substr(0, 31));
  m.strategy_disabled(h.strategy_disabled);
  m.strategy_error(h.strategy_error.substr(0, 127));
  std::vector<fdi::msg::ChannelStatus> chans;
  for (std::size_t c = 0; c < h.channels.size(); ++c) {
    fdi::msg::ChannelStatus cs;
    cs.channel_id(static_cast<std::uint16_t>(c));
    cs.state(to_msg(h.channels[c].state));
    cs.reason_mask(h.channels[c].reasons);
    cs.rejected_samples(h.channels[c].rejected);
    cs.last_epoch(h.channels[c].last_epoch);
    chans.push_back(cs);
  }
  m.channels(chans);
  fdi::msg::RejectCounts r;
#define FDI_SET_REJECTED(name) r.name(h.rejected.name);
  FDI_SAMPLE_REJECT_CATEGORIES(FDI_SET_REJECTED)
#undef FDI_SET_REJECTED
  r.unknown_group(counts.unknown_group);
  r.queue_overrun(counts.queue_overrun);
  r.undecodable(counts.undecodable);
  r.incomplete_epochs(h.rejected.incomplete_epochs);
  m.rejected(r);
  m.gdop(h.gdop);
  fdi::msg::FaultEstimate f;
  f.channel_id(static_cast<std::int16_t>(h.fault.channel));
  f.fault_class(static_cast<fdi::msg::FaultClass>(h.fault.kind));
  f.onset_epoch(static_cast<std::uint64_t>(h.fault.onset_k < 0 ? 0 : h.fault.onset_k));
  f.onset_timestamp_ns(h.fault_onset_timestamp_ns);
  f.magnitude(h.fault.magnitude);
  f.slope_per_s(h.fault.slope_per_s);
  m.fault(f);
}

void fill_recovered(fdi::msg::Recovered& m, const std::string& group_id, config::Quantity q, const RecoveredEstimate& e) {
  m.group_id(group_id);
  m.epoch(e.epoch);
  m.input_epoch(e.input_epoch);
  m.source_timestamp_ns(e.source_timestamp_ns);
  const std::int64_t now = wall_ns();
  m.timestamp_ns(now);
  m.latency_ns(now - e.source_timestamp_ns);
  m.quantity(to_msg(q));
  m.estimate({e.estimate(0), e.estimate(1), e.estimate(2)});
  m.channels_used_mask(e.used_mask);
  m.gdop(e.gdop);
  m.state(to_msg(e.state));
}

void fill_calibration(fdi::msg::Calibration& m, const std::string& group_id, const CalibrationReport& r) {
  constexpr std::size_t kMaxItems = 256;  // the IDL's sequence bound
  m.group_id(group_id);
  m.epoch(static_cast<std::uint64_t>(r.k < 0 ? 0 : r.k));
  m.timestamp_ns(wall_ns());
  m.state(static_cast<fdi::msg::CalibrationState>(r.state));
  auto& items = m.items();
  items.resize(std::min(r.entries.size(), kMaxItems));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const CalibrationEntry& e = r.entries[i];
    items[i].name(e.name.substr(0, 31));
    items[i].unit_id(static_cast<std::int16_t>(e.unit));
    items[i].channel_id(static_cast<std::int16_t>(e.channel));
    items[i].value(e.value);
    items[i].sigma(e.sigma);
  }
}

}  // namespace fdi::dds

namespace fdi::dds {

std::uint8_t diagnostic_level(GroupState s) {
  switch (s) {
    case GroupState::nominal: return 0;  // OK
    case GroupState::fault_detected:
    case GroupState::degraded: return 1;  // WARN
    case GroupState::isolated: return 2;  // ERROR
    case GroupState::stale: return 3;     // STALE
  }
  return 3;
}

namespace {
/// ROS 2's time (builtin_interfaces/Time) of a wall-clock instant [ns since the Unix epoch].
void set_ros_time(builtin_interfaces::msg::dds_::Time_& t, std::int64_t ns) {
  t.sec(static_cast<std::int32_t>(ns / 1'000'000'000));
  t.nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
}

std::string number_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

void fill_diagnostic_status(diagnostic_msgs::msg::dds_::DiagnosticStatus_& s, const std::string& group_id, const GroupModel& g,
                            const GroupHealth& h, const std::string& owner) {
  std::string isolated;
  for (int c : h.isolated_channels) isolated += (isolated.empty() ? "" : ", ") + channel_label(g, c);
  s.level(diagnostic_level(h.state));
  s.name("fdi/" + group_id);
  s.hardware_id(group_id);
  // "ISOLATED: imu2 y"; in another state an isolation still held is named after it
  // ("STALE, isolated: imu2 y": the samples stopped, the verdict stands)
  const std::string state = to_string(h.state);
  s.message(isolated.empty() ? state : h.state == GroupState::isolated ? state + ": " + isolated : state + ", isolated: " + isolated);
  auto kv = [](const std::string& k, const std::string& v) {
    diagnostic_msgs::msg::dds_::KeyValue_ x;
    x.key(k);
    x.value(v);
    return x;
  };
  s.values({kv("state", to_string(h.state)), kv("statistic", number_text(h.statistic)), kv("threshold", number_text(h.threshold)),
            kv("strategy", h.strategy), kv("isolated_channels", isolated.empty() ? "none" : isolated), kv("owner", owner)});
}

std::int64_t estimate_instant_ns(const RecoveredEstimate& e, double rate_hz) {
  if (e.source_timestamp_ns <= 0) return 0;
  return e.source_timestamp_ns - static_cast<std::int64_t>(std::llround(static_cast<double>(e.input_epoch - e.epoch) * 1e9 / rate_hz));
}

namespace {
/// A 3x3 covariance into a ROS 2 message's row-major float64[9]; [0] = -1 when it is not known
/// (not finite, or zero: no noise seen yet).
template <class Array>
void set_covariance(Array& out, const Eigen::Matrix3d& cov, double scale) {
  const bool known = cov.allFinite() && cov.trace() > 0.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(3 * r + c)] = known ? cov(r, c) * scale : 0.0;
  if (!known) out[0] = -1.0;
}
}  // namespace

void fill_ros2_imu(sensor_msgs::msg::dds_::Imu_& m, const RecoveredEstimate& e, const std::string& frame_id, double rate_hz) {
  constexpr double kRadPerDeg = units::deg_to_rad(1.0);
  // the instant the estimate is for: its epoch's, the filters' delay before the newest input's
  const std::int64_t instant = estimate_instant_ns(e, rate_hz);
  set_ros_time(m.header().stamp(), instant > 0 ? instant : wall_ns());
  m.header().frame_id(frame_id);
  m.orientation().x(0.0);
  m.orientation().y(0.0);
  m.orientation().z(0.0);
  m.orientation().w(1.0);
  m.orientation_covariance().fill(0.0);
  m.orientation_covariance()[0] = -1.0;  // no orientation
  m.angular_velocity().x(e.estimate.x() * kRadPerDeg);
  m.angular_velocity().y(e.estimate.y() * kRadPerDeg);
  m.angular_velocity().z(e.estimate.z() * kRadPerDeg);
  set_covariance(m.angular_velocity_covariance(), e.covariance_deg2_s2, kRadPerDeg * kRadPerDeg);
  m.linear_acceleration().x(0.0);
  m.linear_acceleration().y(0.0);
  m.linear_acceleration().z(0.0);
  m.linear_acceleration_covariance().fill(0.0);
  m.linear_acceleration_covariance()[0] = -1.0;  // none (fill_ros2_imu_linear_acceleration gives it)
}

void fill_ros2_imu_linear_acceleration(sensor_msgs::msg::dds_::Imu_& m, const RecoveredEstimate& a, double rate_hz) {
  const std::int64_t instant = estimate_instant_ns(a, rate_hz);
  const std::int64_t stamp = ros_time_ns(m.header().stamp());
  const auto tolerance_ns = static_cast<std::int64_t>(2e9 / rate_hz);
  if (instant <= 0 || std::llabs(instant - stamp) > tolerance_ns || !a.estimate.allFinite()) return;
  m.linear_acceleration().x(a.estimate.x());
  m.linear_acceleration().y(a.estimate.y());
  m.linear_acceleration().z(a.estimate.z());
  set_covariance(m.linear_acceleration_covariance(), a.covariance_deg2_s2, 1.0);  // the group's unit squared: (m/s^2)^2
}

std::int64_t ros_time_ns(const builtin_interfaces::msg::dds_::Time_& t) {
  return static_cast<std::int64_t>(t.sec()) * 1'000'000'000 + static_cast<std::int64_t>(t.nanosec());
}

std::array<double, 3> unit_values_of(const sensor_msgs::msg::dds_::Imu_& m, bool angular_rate) {
  if (angular_rate) {
    const auto& w = m.angular_velocity();
    return {units::rad_to_deg(w.x()), units::rad_to_deg(w.y()), units::rad_to_deg(w.z())};
  }
  const auto& a = m.linear_acceleration();
  return {a.x(), a.y(), a.z()};
}

void stamp_diagnostics(diagnostic_msgs::msg::dds_::DiagnosticArray_& a) {
  set_ros_time(a.header().stamp(), wall_ns());
  a.header().frame_id("");
}

void fill_ros2_health(fdi_msgs::msg::dds_::Health_& m, const fdi::msg::Health& h, const GroupModel& g, const std::string& owner) {
  set_ros_time(m.header().stamp(), h.timestamp_ns());
  m.header().frame_id(h.group_id().to_string());
  m.group_id(h.group_id().to_string());
  m.message_seq(h.message_seq());
  // the fdi_msgs constants are the IDL enumerators' numbers (ros2/fdi_msgs/msg/*.msg)
  m.state(static_cast<std::uint8_t>(h.state()));
  m.quantity(static_cast<std::uint8_t>(h.quantity()));
  m.statistic(h.statistic());
  m.threshold(h.threshold());
  m.can_detect(h.can_detect());
  m.isolated_channel(h.isolated_channel());
  m.isolated_channels(h.isolated_channels());
  m.isolated_channel_names().clear();
  for (std::uint16_t c : h.isolated_channels()) m.isolated_channel_names().push_back(channel_label(g, c));
  m.isolation_delay_s(h.isolation_delay_s());
  m.detection_epoch(h.detection_epoch());
  m.last_epoch(h.last_epoch());
  m.strategy(h.strategy().to_string());
  m.strategy_disabled(h.strategy_disabled());
  m.strategy_error(h.strategy_error().to_string());
  m.owner(owner);
  m.channels().resize(h.channels().size());
  for (std::size_t i = 0; i < h.channels().size(); ++i) {
    const fdi::msg::ChannelStatus& c = h.channels()[i];
    fdi_msgs::msg::dds_::ChannelStatus_& o = m.channels()[i];
    o.channel_id(c.channel_id());
    o.name(channel_label(g, c.channel_id()));
    o.state(static_cast<std::uint8_t>(c.state()));
    o.reason_mask(c.reason_mask());
    o.rejected_samples(c.rejected_samples());
    o.last_epoch(c.last_epoch());
  }
  const fdi::msg::RejectCounts& r = h.rejected();
  fdi_msgs::msg::dds_::RejectCounts_& o = m.rejected();
#define FDI_COPY_REJECTED(name) o.name(r.name());
  FDI_SAMPLE_REJECT_CATEGORIES(FDI_COPY_REJECTED)  // the per-sample categories, then the other counts
#undef FDI_COPY_REJECTED
  o.unknown_group(r.unknown_group());
  o.incomplete_epochs(r.incomplete_epochs());
  o.queue_overrun(r.queue_overrun());
  o.undecodable(r.undecodable());
  m.gdop(h.gdop());
  const fdi::msg::FaultEstimate& f = h.fault();
  m.fault().channel_id(f.channel_id());
  m.fault().fault_class(static_cast<std::uint8_t>(f.fault_class()));
  m.fault().onset_epoch(f.onset_epoch());
  m.fault().onset_timestamp_ns(f.onset_timestamp_ns());
  m.fault().magnitude(f.magnitude());
  m.fault().slope_per_s(f.slope_per_s());
}

void fill_ros2_calibration(fdi_msgs::msg::dds_::Calibration_& m, const fdi::msg::Calibration& c, const std::string& owner) {
  set_ros_time(m.header().stamp(), c.timestamp_ns());
  m.header().frame_id(c.group_id().to_string());
  m.group_id(c.group_id().to_string());
  m.epoch(c.epoch());
  m.state(static_cast<std::uint8_t>(c.state()));
  m.owner(owner);
  m.items().resize(c.items().size());
  for (std::size_t i = 0; i < c.items().size(); ++i) {
    m.items()[i].name(c.items()[i].name().to_string());
    m.items()[i].unit_id(c.items()[i].unit_id());
    m.items()[i].channel_id(c.items()[i].channel_id());
    m.items()[i].value(c.items()[i].value());
    m.items()[i].sigma(c.items()[i].sigma());
  }
}

}  // namespace fdi::dds
