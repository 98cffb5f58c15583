#include "publisher.hpp"

#include "fdi/dds/convert.hpp"

namespace fdi::service {

namespace {
dds::OutputQos output_qos(const config::ServiceConfig& cfg) {
  dds::OutputQos q;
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
      calibration_writer_(domain.make_calibration_writer(qos_)) {}

void HealthPublisher::publish(const EngineOutput& out) {
  for (const RecoveredOut& r : out.recovered) {
    const auto& g = cfg_.groups[r.group];
    dds::fill_recovered(rec_, g.id, g.quantity, r.estimate);
    recovered_writer_->write(&rec_);
  }
  for (const HealthOut& h : out.health) {
    const auto& g = cfg_.groups[h.group];
    dds::fill_health(health_, g.id, g.quantity, h.health, {h.unknown_group, h.queue_overrun, h.undecodable}, h.seq);
    health_writer_->write(&health_);
  }
  for (const CalibrationOut& c : out.calibration) {
    dds::fill_calibration(calibration_, cfg_.groups[c.group].id, c.report);
    calibration_writer_->write(&calibration_);
  }
}

}  // namespace fdi::service
