#pragma once
// A sensor group as its config describes it: geometry, one spec per channel, filters, the
// detection threshold, an optional helper, and the isolation strategy chosen.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "fdi/model/filter_spec.hpp"
#include "fdi/model/geometry.hpp"
#include "fdi/model/sensor_spec.hpp"

namespace fdi {

/// The isolation strategy chosen in a group's config: a plugin name and its own settings.
struct IsolationConfig {
  std::string plugin;  // "" = none (detection only)
  std::vector<std::pair<std::string, std::string>> params;  // flattened YAML subtree
  std::string source;  // "file:line" of the isolation key, for error messages
  /// "file:line" of each setting, parallel to params when loaded from a file (may be shorter
  /// when settings were added in code).
  std::vector<std::string> param_sources;
  /// The value of setting `key`, or nullptr.
  const std::string* find(const std::string& key) const {
    for (const auto& kv : params)
      if (kv.first == key) return &kv.second;
    return nullptr;
  }
  /// Sets `key` in place, or appends it (without a source) when the file does not have it.
  void set(const std::string& key, const std::string& value) {
    for (auto& kv : params)
      if (kv.first == key) {
        kv.second = value;
        return;
      }
    params.emplace_back(key, value);
  }
  /// Where `key` is set, or the isolation key's source.
  const std::string& source_of(const std::string& key) const {
    for (std::size_t i = 0; i < params.size() && i < param_sources.size(); ++i)
      if (params[i].first == key) return param_sources[i];
    return source;
  }
};

/// A 3-axis unit (a MEMS IMU's gyro triad): its rotation to the body frame and one spec per
/// axis. Its channels are unit x axis (x, y, z), consecutive in the group's channel order.
struct UnitSpec {
  std::string name;
  Eigen::Matrix3d body_from_unit = Eigen::Matrix3d::Identity();  // column a = axis a in body
  std::array<SensorSpec, 3> axes;
  int first_channel = 0;  // channel of its x axis (set by GroupModel::add_unit)
};

/// A sensor group: geometry, one spec per channel, filters and the detection threshold,
/// plus an optional helper (aux sensor or cluster on a 5th axis) used only for isolation.
/// Channels: the single-axis sensors first (rows of the geometry), then each unit's x, y, z.
struct GroupModel {
  std::string name;
  MatrixX3 h;
  std::vector<SensorSpec> sensors;
  FilterSpec filters;
  double sample_rate_hz = 100.0;
  double tau_deg_s = 4e-5;
  int helper_count = 0;                                   // 0, 1 (aux) or N (cluster)
  Eigen::Vector3d helper_axis = Eigen::Vector3d::Zero();  // shared by all helpers
  SensorSpec helper_spec;
  IsolationConfig isolation;
  std::vector<UnitSpec> units;    // 3-axis units (their rows are in h and sensors too)
  std::vector<int> channel_unit;  // per main channel: its unit, or -1 (a single-axis sensor)
  std::vector<int> channel_axis;  // per main channel: 0, 1, 2 (x, y, z of its unit), or -1
  double dt_s() const { return 1.0 / sample_rate_hz; }
  /// Appends a unit's three channels (rows of h, specs, channel_unit/axis); call after the
  /// single-axis sensors are in h and sensors.
  void add_unit(UnitSpec unit);
  /// Single-axis sensors (the channels before the first unit's).
  int single_axis_count() const { return static_cast<int>(h.rows()) - 3 * static_cast<int>(units.size()); }
  /// H with the helper axis appended as a last row (when there is a helper).
  MatrixX3 h_with_helper() const;
};

/// Throws ModelError if the group cannot be run (geometry, specs, filters, channel count).
/// A group of single-axis sensors keeps the thesis's rule (no coplanar triad); a group with
/// units is judged by isolability_problems() instead (co-aligned units are valid).
void validate_group(const GroupModel& group);

/// Problems of a redundant set judged by its parity signatures (any geometry, co-aligned
/// units included): H must have rank 3; every single-channel fault must be detectable (its
/// signature s_j = column j of the left null space of H is not zero) and distinguishable from
/// every other (no two signatures parallel). `names` label the channels in the messages.
std::vector<GeometryProblem> isolability_problems(const MatrixX3& h, const std::vector<std::string>& names);
/// "unit dot1 x", "sensor 3": how messages name channel i.
std::string channel_name(const GroupModel& group, int channel);
/// "dot1 x", "sensor 3": the same without the word "unit" (ROS 2's /diagnostics messages).
std::string channel_label(const GroupModel& group, int channel);

}  // namespace fdi
