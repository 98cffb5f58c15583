#pragma once
// YAML configuration (shell side). Parse, then validate; yaml-cpp stays out of this header.
// Every error names the file, the 1-based line and the dotted key.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/runtime/epoch_aligner.hpp"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/simulation/sensor_model.hpp"
#include "fdi/simulation/trajectory.hpp"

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

enum class FileKind { sensor_model, group, experiment, service, scenario };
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

/// What a group measures; fixes the unit of its values on the wire.
enum class Quantity { angular_rate, specific_force };
const char* to_string(Quantity q);
const char* unit_of(Quantity q);  // "deg/s" or "m/s^2"

/// One group the service runs: a wire id, the quantity and its group model (with plugin).
struct ServiceGroup {
  std::string id;
  Quantity quantity = Quantity::angular_rate;
  GroupModel group;
  std::string source;  // "file:line" of the entry
};

/// configs/service.yaml
struct ServiceConfig {
  std::string name = "fdi-service";
  int domain_id = 0;
  std::string log_level = "info";
  long heartbeat_ms = 1000;        // health is also published at this period
  long deadline_ms = 200;          // DDS deadline per sample instance; also the stale timeout
  long liveliness_lease_ms = 1000; // writers of samples assert liveliness within this lease
  AlignerConfig alignment;         // buffer_epochs, timeout (stale_ns follows deadline_ms)
  std::vector<ServiceGroup> groups;
};

/// A wire-level fault the simulator can inject to test the service's input checks.
struct BadSampleSpec {
  enum class Kind { nan, pos_inf, neg_inf, beyond_range, duplicate_epoch, old_epoch, unknown_channel, wrong_group };
  Kind kind = Kind::nan;
  long epoch = 0;
  int channel = 0;  // 0-based
};
const char* to_string(BadSampleSpec::Kind k);

/// Replay of a 3-axis IMU log (sec. 4.8): m = H m3 (+ white noise raising it by 2/sqrt(3)).
struct ReplaySpec {
  std::string file;               // CSV, one row per epoch
  std::vector<int> columns{0, 1, 2};  // 0-based columns of x, y, z
  double scale = 1.0;             // log unit -> group unit (e.g. 57.2958 for rad/s -> deg/s)
  double log_noise_sigma = 0.0;   // noise of the log, group unit; adds N(0, sigma/sqrt(3))
};

struct ScenarioGroup {
  std::string id;
  Quantity quantity = Quantity::angular_rate;
  GroupModel group;
  Trajectory trajectory;  // the scenario's unless the group gives its own
  std::vector<FaultSpec> faults;
  std::vector<BadSampleSpec> bad_samples;
  std::optional<ReplaySpec> replay;
};

/// configs/scenarios/*.yaml
struct ScenarioConfig {
  std::string name;
  double duration_s = 30.0;
  bool real_time = true;
  double rate_hz = 0.0;          // 0 = the groups' own sample rate
  double start_delay_s = 1.0;    // wait after the writer is created (discovery)
  std::uint64_t seed = 1;
  Trajectory trajectory;
  std::vector<ScenarioGroup> groups;
  double effective_rate_hz() const { return rate_hz > 0.0 ? rate_hz : groups.front().group.sample_rate_hz; }
};

ServiceConfig load_service(const std::string& path);
ServiceConfig parse_service(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");
ScenarioConfig load_scenario(const std::string& path);
ScenarioConfig parse_scenario(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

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
