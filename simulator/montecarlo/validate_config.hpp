#pragma once
// `fdi-montecarlo validate`: any project config file, its kind taken from the top-level key,
// validated fully through its schema, and the plugin a group names loaded and initialised.
// This is the one place that sees every schema and the plugin host.
#include <string>

namespace fdi::config {

enum class FileKind { sensor_model, group, experiment, service, scenario, recording_format, attitude_study };
const char* to_string(FileKind kind);

/// Loads any project config file (kind from its top-level key) and validates it fully,
/// initialising each group's plugin. Throws ConfigError.
FileKind validate_file(const std::string& path);

}  // namespace fdi::config
