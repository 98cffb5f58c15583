#pragma once
// YAML configuration (shell side). Parse, then validate; yaml-cpp stays out of this header.
// Every error names the file, the 1-based line and the dotted key.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/faults.hpp"
#include "fdi/montecarlo.hpp"
#include "fdi/sensor_model.hpp"
#include "fdi/trajectory.hpp"

namespace fdi::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when the file itself cannot be read
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

enum class FileKind { sensor_model, group, experiment };
const char* to_string(FileKind kind);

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

// Loaders from files. Relative paths inside a file are resolved against its directory.
SensorSpec load_sensor_model(const std::string& path);
GroupModel load_group(const std::string& path);
ExperimentConfig load_experiment(const std::string& path);

// Parsers from text (tests). `file` names the source in errors, `base_dir` resolves paths.
SensorSpec parse_sensor_model(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");
GroupModel parse_group(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");
ExperimentConfig parse_experiment(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

/// Loads any project config file (kind from its top-level key) and validates it fully.
FileKind validate_file(const std::string& path);

/// Sets one numeric fault parameter by its key name; false if the name is unknown.
bool set_fault_parameter(FaultSpec& fault, const std::string& key, double value);

}  // namespace fdi::config
