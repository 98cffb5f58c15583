#pragma once
// The schemas of the sensor-model and group files, shared by every program that reads a
// group (service, simulator, Monte Carlo, geometry, bench). Relative paths inside a file are
// resolved against its directory.
#include <string>

#include "fdi/config/reader.hpp"
#include "fdi/model/group_model.hpp"
#include "fdi/model/sensor_spec.hpp"

namespace fdi::config {

/// The value of a `sensor_model:` key (or an inline `model:` mapping).
SensorSpec sensor_model_from(const Node& c);
/// `model:`: a path to a sensor-model file or an inline sensor_model mapping.
SensorSpec sensor_model_ref(const Node& c);
/// The value of a `group:` key (or an inline `group:` / `config:` mapping).
GroupModel group_from(const Node& c);
/// `group:` / `config:`: a path to a group file or an inline group mapping.
GroupModel group_ref(const Node& c);

// Loaders from files.
SensorSpec load_sensor_model(const std::string& path);
GroupModel load_group(const std::string& path);

// Parsers from text (tests). `file` names the source in errors, `base_dir` resolves paths.
SensorSpec parse_sensor_model(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");
GroupModel parse_group(const std::string& yaml, const std::string& file, const std::string& base_dir = ".");

}  // namespace fdi::config
