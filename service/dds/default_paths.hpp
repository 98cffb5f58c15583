#pragma once
// Where the executables find their default config files: the source tree they were built
// from, then the install prefix (share/fdi/configs).
#include <filesystem>
#include <string>

namespace fdi::paths {

inline std::string default_config(const std::string& relative) {
  namespace fs = std::filesystem;
  const fs::path candidates[] = {fs::path(FDI_SOURCE_CONFIG_DIR) / relative, fs::path(FDI_INSTALL_CONFIG_DIR) / relative};
  for (const auto& p : candidates) {
    std::error_code ec;
    if (fs::exists(p, ec)) return p.string();
  }
  return candidates[0].string();  // the error then names the first place looked
}

}  // namespace fdi::paths
