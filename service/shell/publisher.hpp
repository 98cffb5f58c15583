#pragma once
// The service's publisher (DDS): writes the engine's outputs as fdi/recovered, fdi/health and
// fdi/calibration.
#include <fastdds/dds/publisher/DataWriter.hpp>

#include "fdi/dds/domain.hpp"
#include "fdi/service/engine.hpp"
#include "fdi.h"

namespace fdi::service {

class HealthPublisher {
 public:
  /// Makes the health, recovered and calibration writers on `domain`; groups come from the engine's config.
  HealthPublisher(dds::Domain& domain, const config::ServiceConfig& cfg);
  /// Writes every recovered estimate, health and calibration report of one engine step.
  void publish(const EngineOutput& out);
  /// The fdi/health writer (hot standby tells this instance's samples from the others' by it).
  const eprosima::fastdds::dds::DataWriter* health_writer() const { return health_writer_; }

 private:
  const config::ServiceConfig& cfg_;
  dds::OutputQos qos_;  // the three output writers' (ownership strength, deadline)
  eprosima::fastdds::dds::DataWriter* health_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* recovered_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* calibration_writer_ = nullptr;
  fdi::msg::Recovered rec_;  // reused: no allocation per epoch
  fdi::msg::Health health_;
  fdi::msg::Calibration calibration_;
};

}  // namespace fdi::service
