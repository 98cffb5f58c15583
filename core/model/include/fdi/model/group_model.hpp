#pragma once
// A sensor group as its config describes it: geometry, one spec per channel, filters, the
// detection threshold, an optional helper, and the isolation strategy chosen.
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

/// A sensor group: geometry, one spec per channel, filters and the detection threshold,
/// plus an optional helper (aux sensor or cluster on a 5th axis) used only for isolation.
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
  double dt_s() const { return 1.0 / sample_rate_hz; }
  /// H with the helper axis appended as a last row (when there is a helper).
  MatrixX3 h_with_helper() const;
};

/// Throws ModelError if the group cannot be run (geometry, specs, filters, channel count).
void validate_group(const GroupModel& group);

}  // namespace fdi
