#pragma once
// The Monte Carlo experiment schema (configs/experiments/*.yaml), through the generic reader.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/config/fault_config.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/trajectory.hpp"

namespace fdi::config {

enum class Protocol { false_alarm, detection, isolation };

/// A Monte Carlo experiment: a group, a protocol and a sweep.
struct ExperimentConfig {
  std::string name;
  GroupModel group;
  Protocol protocol = Protocol::false_alarm;
  long runs = 300;
  std::uint64_t seed = 1;
  double duration_s = 600.0;
  Trajectory trajectory;
  std::vector<double> taus_deg_s;
  std::optional<FaultSpec> fault;  // base fault (detection protocol)
  std::string sweep_parameter;     // fault parameter swept, e.g. "magnitude_deg_s" ("" = none)
  std::vector<double> sweep_values;
};

/// The value of an `experiment:` key.
ExperimentConfig experiment_from(const Node& c);
ExperimentConfig load_experiment(const std::string& path);
ExperimentConfig parse_experiment(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

}  // namespace fdi::config
