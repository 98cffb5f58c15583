#include "publisher.hpp"

#include "fdi/dds/convert.hpp"

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>

namespace fdi::service {

namespace {
dds::OutputQos output_qos(const config::ServiceConfig& cfg) {
  dds::OutputQos q;
  q.ownership = cfg.exclusive_outputs ? dds::Ownership::exclusive : dds::Ownership::shared;
  q.ownership_strength = cfg.ownership_strength;
  q.heartbeat_ms = cfg.heartbeat_ms;
  q.participant_lease_ms = dds::service_participant_lease_ms(cfg.security.enabled());
  return q;
}
}  // namespace

HealthPublisher::HealthPublisher(dds::Domain& domain, const config::ServiceConfig& cfg)
    : cfg_(cfg),
      qos_(output_qos(cfg)),
      health_writer_(domain.make_health_writer(qos_)),
      recovered_writer_(domain.make_recovered_writer(qos_)),
      calibration_writer_(domain.make_calibration_writer(qos_)),
      standby_writer_(cfg.exclusive_outputs ? nullptr : domain.make_standby_writer(qos_)) {
  if (cfg.ros2_diagnostics) {
    diagnostics_writer_ = domain.make_diagnostics_writer();
    last_health_.resize(cfg.groups.size());
    has_health_.assign(cfg.groups.size(), false);
    diagnostics_sent_ns_.assign(cfg.groups.size(), 0);
  }
  if (cfg.ros2_imu) {
    imu_writers_.assign(cfg.groups.size(), nullptr);
    for (std::size_t gi = 0; gi < cfg.groups.size(); ++gi)
      if (cfg.groups[gi].quantity == config::Quantity::angular_rate) imu_writers_[gi] = domain.make_ros2_imu_writer(cfg.groups[gi].id);
    accel_history_.resize(cfg.groups.size());
  }
  for (std::size_t gi = 0; gi < cfg.groups.size(); ++gi) {
    if (cfg.ros2_health) ros2_health_writers_.push_back(domain.make_ros2_health_writer(cfg.groups[gi].id));
    if (cfg.ros2_calibration) ros2_calibration_writers_.push_back(domain.make_ros2_calibration_writer(cfg.groups[gi].id));
  }
  health_readers_total_.assign(1 + ros2_health_writers_.size(), 0);
}

void HealthPublisher::write_imu(const EngineOutput& out, const std::function<bool(std::size_t)>& owns) {
  for (const RecoveredOut& r : out.recovered)  // the accelerometers' first: a gyro estimate of this step takes its own instant's
    if (cfg_.groups[r.group].quantity == config::Quantity::specific_force) {
      auto& h = accel_history_[r.group];
      h.push_back(r.estimate);
      if (h.size() > kAccelHistory) h.pop_front();
    }
  for (const RecoveredOut& r : out.recovered) {
    eprosima::fastdds::dds::DataWriter* w = imu_writers_[r.group];
    if (!w || !owns(r.group)) continue;
    const config::ServiceGroup& g = cfg_.groups[r.group];
    dds::fill_ros2_imu(imu_, r.estimate, cfg_.ros2_frame_id, g.group.sample_rate_hz);
    if (g.paired_accelerometers >= 0) {
      const auto a = static_cast<std::size_t>(g.paired_accelerometers);
      const double rate_hz = cfg_.groups[a].group.sample_rate_hz;
      const std::int64_t want = dds::ros_time_ns(imu_.header().stamp());
      const RecoveredEstimate* best = nullptr;  // the accelerometer estimate nearest the gyros' instant
      std::int64_t best_ns = 0;
      for (const RecoveredEstimate& e : accel_history_[a]) {
        const std::int64_t d = std::llabs(dds::estimate_instant_ns(e, rate_hz) - want);
        if (!best || d < best_ns) best = &e, best_ns = d;
      }
      if (best) dds::fill_ros2_imu_linear_acceleration(imu_, *best, rate_hz);
    }
    w->write(&imu_);
  }
}

void HealthPublisher::write_diagnostics(const EngineOutput& out, std::int64_t now_ns, const std::function<bool(std::size_t)>& owns) {
  constexpr std::int64_t kPeriodNs = 1'000'000'000;  // at least 1 Hz, as ROS's diagnostic_updater
  std::vector<bool> due(cfg_.groups.size(), false);
  for (const HealthOut& h : out.health) {
    last_health_[h.group] = h.health;
    has_health_[h.group] = true;
    due[h.group] = true;
  }
  for (std::size_t gi = 0; gi < due.size(); ++gi)
    if (has_health_[gi] && now_ns - diagnostics_sent_ns_[gi] >= kPeriodNs) due[gi] = true;
  diagnostics_.status().clear();
  for (std::size_t gi = 0; gi < due.size(); ++gi) {
    if (!due[gi] || !owns(gi)) continue;
    diagnostic_msgs::msg::dds_::DiagnosticStatus_ st;
    dds::fill_diagnostic_status(st, cfg_.groups[gi].id, cfg_.groups[gi].group, last_health_[gi], cfg_.name);
    diagnostics_.status().push_back(std::move(st));
    diagnostics_sent_ns_[gi] = now_ns;
  }
  if (diagnostics_.status().empty()) return;
  dds::stamp_diagnostics(diagnostics_);
  diagnostics_writer_->write(&diagnostics_);
}

bool HealthPublisher::health_reader_joined() {
  bool joined = false;
  for (std::size_t i = 0; i < health_readers_total_.size(); ++i) {
    eprosima::fastdds::dds::DataWriter* w = i == 0 ? health_writer_ : ros2_health_writers_[i - 1];
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    // total_count, not current_count_change: a reader leaving and another joining between two
    // calls leave the current count where it was
    if (w->get_publication_matched_status(st) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) continue;
    joined = joined || st.total_count > health_readers_total_[i];
    health_readers_total_[i] = st.total_count;
  }
  return joined;
}

void HealthPublisher::write_native(const EngineOutput& out, const std::function<bool(std::size_t)>& owns) {
  // exclusive: every instance writes, DDS gives readers the owner's samples
  auto writes = [&](std::size_t gi) { return qos_.ownership == dds::Ownership::exclusive || owns(gi); };
  for (const RecoveredOut& r : out.recovered) {
    if (!writes(r.group)) continue;
    const auto& g = cfg_.groups[r.group];
    dds::fill_recovered(rec_, g.id, g.quantity, r.estimate);
    recovered_writer_->write(&rec_);
  }
  for (const HealthOut& h : out.health) {
    const auto& g = cfg_.groups[h.group];
    dds::fill_health(health_, g.id, g.quantity, h.health, {h.unknown_group, h.queue_overrun, h.undecodable}, h.seq);
    if (standby_writer_) standby_writer_->write(&health_);
    if (writes(h.group)) health_writer_->write(&health_);
    if (!ros2_health_writers_.empty() && owns(h.group)) {  // (the owner only, also when exclusive)
      dds::fill_ros2_health(ros2_health_, health_, g.group, cfg_.name);
      ros2_health_writers_[h.group]->write(&ros2_health_);
    }
  }
  for (const CalibrationOut& c : out.calibration) {
    const bool ros2 = !ros2_calibration_writers_.empty() && owns(c.group);
    if (!writes(c.group) && !ros2) continue;
    dds::fill_calibration(calibration_, cfg_.groups[c.group].id, c.report);
    if (writes(c.group)) calibration_writer_->write(&calibration_);
    if (ros2) {
      dds::fill_ros2_calibration(ros2_calibration_, calibration_, cfg_.name);
      ros2_calibration_writers_[c.group]->write(&ros2_calibration_);
    }
  }
}

}  // namespace fdi::service
