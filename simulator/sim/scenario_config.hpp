#pragma once
// The simulator's scenario schema (configs/scenarios/*.yaml), through the generic reader.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/config/reader.hpp"
#include "fdi/config/wire_group.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/trajectory.hpp"

namespace fdi::config {

/// A wire-level fault the simulator can inject to test the service's input checks.
struct BadSampleSpec {
  enum class Kind { nan, pos_inf, neg_inf, beyond_range, duplicate_epoch, old_epoch, unknown_channel, wrong_group, unknown_unit };
  Kind kind = Kind::nan;
  long epoch = 0;
  int channel = 0;  // 0-based (unknown_unit: none; it sends unit 1's values under a unit id the group lacks)
};
const char* to_string(BadSampleSpec::Kind k);

/// Replay of a 3-axis IMU log (sec. 4.8): m = H m3 (+ white noise raising it by 2/sqrt(3)).
struct ReplaySpec {
  std::string file;               // CSV, one row per epoch
  std::vector<int> columns{0, 1, 2};  // 0-based columns of x, y, z
  double scale = 1.0;             // log unit -> group unit (e.g. 57.2958 for rad/s -> deg/s)
  double log_noise_sigma = 0.0;   // noise of the log, group unit; adds N(0, sigma/sqrt(3))
};

/// Replay of a multi-unit recording (fdi::recording): its units are the group's, in order.
struct RecordingSpec {
  recording::RecordingFormat format;
  std::string path;    // the recording's directory (or file), resolved
  std::string source;  // file:line of the `recording` key
};

/// How a group's samples go on the wire: one fdi/sample per channel, or one fdi/unit_sample per
/// 3-axis unit (its single-axis sensors and helpers, if any, still per channel).
enum class WireMode { channel, unit };

struct ScenarioGroup {
  std::string id;
  Quantity quantity = Quantity::angular_rate;
  GroupModel group;
  Trajectory trajectory;  // the scenario's unless the group gives its own
  std::vector<FaultSpec> faults;
  std::vector<BadSampleSpec> bad_samples;
  std::optional<ReplaySpec> replay;
  std::optional<RecordingSpec> recording;
  WireMode wire = WireMode::channel;  // default: unit for a recording, channel otherwise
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

/// The value of a `scenario:` key.
ScenarioConfig scenario_from(const Node& c);
ScenarioConfig load_scenario(const std::string& path);
ScenarioConfig parse_scenario(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

}  // namespace fdi::config
