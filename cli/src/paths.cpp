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

namespace {
/// $env entries, then <exe>/relative, then (developer builds only) dev_dir.
std::vector<std::string> search_dirs(const char* env, const char* relative, const char* dev_dir) {
  std::vector<std::string> dirs;
  split_env(env, dirs);
  if (auto d = from_exe(relative); !d.empty()) dirs.push_back(d);
  if (dev_dir) dirs.emplace_back(dev_dir);
  return dirs;
}
}  // namespace

#ifndef FDI_DEV_PLUGIN_DIR
#define FDI_DEV_PLUGIN_DIR nullptr
#endif
#ifndef FDI_DEV_CONFIG_DIR
#define FDI_DEV_CONFIG_DIR nullptr
#endif

std::vector<std::string> plugin_dirs() { return search_dirs("FDI_PLUGIN_PATH", FDI_REL_BIN_TO_PLUGINS, FDI_DEV_PLUGIN_DIR); }

std::vector<std::string> config_dirs() { return search_dirs("FDI_CONFIG_DIR", FDI_REL_BIN_TO_CONFIGS, FDI_DEV_CONFIG_DIR); }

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
