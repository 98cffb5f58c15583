#include "fdi/paths.hpp"

#include <cstdlib>
#include <sstream>
#include <system_error>

namespace fdi::paths {
namespace fs = std::filesystem;

namespace {
void split_env(const char* name, std::vector<std::string>& out) {
  const char* env = std::getenv(name);
  if (!env) return;
  std::stringstream ss(env);
  std::string d;
  while (std::getline(ss, d, ':'))
    if (!d.empty()) out.push_back(d);
}
std::string from_exe(const char* relative) {
  const fs::path exe = executable_dir();
  if (exe.empty()) return "";
  return (exe / relative).lexically_normal().string();
}
bool is_there(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}
}  // namespace

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::vector<std::string> plugin_dirs() {
  std::vector<std::string> dirs;
  split_env("FDI_PLUGIN_PATH", dirs);
  if (auto d = from_exe(FDI_REL_BIN_TO_PLUGINS); !d.empty()) dirs.push_back(d);
#ifdef FDI_DEV_PLUGIN_DIR
  dirs.emplace_back(FDI_DEV_PLUGIN_DIR);
#endif
  return dirs;
}

std::vector<std::string> config_dirs() {
  std::vector<std::string> dirs;
  split_env("FDI_CONFIG_DIR", dirs);
  if (auto d = from_exe(FDI_REL_BIN_TO_CONFIGS); !d.empty()) dirs.push_back(d);
#ifdef FDI_DEV_CONFIG_DIR
  dirs.emplace_back(FDI_DEV_CONFIG_DIR);
#endif
  return dirs;
}

std::string find_config(const std::string& relative) {
  const auto dirs = config_dirs();
  for (const auto& d : dirs)
    if (is_there(fs::path(d) / relative)) return (fs::path(d) / relative).string();
  return dirs.empty() ? relative : (fs::path(dirs.front()) / relative).string();
}

std::string service_config() {
  // FDI_SYSCONF_DIR is absolute (/etc) for a /usr install, else relative to the executable
  const fs::path sysconf(FDI_SYSCONF_DIR);
  const fs::path etc = sysconf.is_absolute() ? sysconf : fs::path(from_exe(FDI_SYSCONF_DIR));
  if (!etc.empty() && is_there(etc / "fdi" / "service.yaml")) return (etc / "fdi" / "service.yaml").string();
  return find_config("service.yaml");
}

}  // namespace fdi::paths
