#pragma once
// Where the executables find their plugins and configs: relative to their own location, so that
// an installed tree can be moved, and through environment variables. Nothing from the build or
// source tree is baked in, unless the developer option FDI_DEV_PATHS asks for it (then those
// directories are searched last).
#include <filesystem>
#include <string>
#include <vector>

namespace fdi::paths {

/// The directory of the running executable (/proc/self/exe), or "" if unknown.
std::filesystem::path executable_dir();

/// Plugin directories, in order: $FDI_PLUGIN_PATH (colon-separated), <exe>/<bindir -> plugin
/// dir> (../lib/fdi/plugins installed; the build tree mirrors that layout), then the
/// developer's build tree if FDI_DEV_PATHS.
std::vector<std::string> plugin_dirs();

/// Config directories, in order: $FDI_CONFIG_DIR, <exe>/../share/fdi/configs, then the
/// source tree's configs/ if FDI_DEV_PATHS.
std::vector<std::string> config_dirs();

/// The first of config_dirs() holding `relative`; if none does, the first candidate (so that
/// the error names a place that was looked at).
std::string find_config(const std::string& relative);

/// The service's default config: <sysconfdir>/fdi/service.yaml if it exists (/etc/fdi for an
/// installed package), else find_config("service.yaml").
std::string service_config();

}  // namespace fdi::paths
