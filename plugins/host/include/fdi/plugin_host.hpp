#pragma once
// Loads isolation-strategy plugins (plugins/sdk/include/fdi/plugin_sdk.h) and adapts them to
// the core's IsolationStrategy. dlopen(RTLD_NOW | RTLD_LOCAL); the ABI is checked; the library
// stays loaded while any strategy made from it lives.
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fdi/runtime/isolation.hpp"
#include "fdi/model/group_model.hpp"

struct fdi_plugin_descriptor;
struct fdi_strategy;

namespace fdi {

/// Any plugin failure during set-up: names the plugin and the path.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// An initialize error about one of the strategy's settings (fdi_error.key).
  PluginError(const std::string& what, std::string setting) : std::runtime_error(what), setting_(std::move(setting)) {}
  /// That setting's name, or "" (the error is not about one setting).
  const std::string& setting() const { return setting_; }

 private:
  std::string setting_;
};

class LoadedPlugin {
 public:
  LoadedPlugin(void* handle, const fdi_plugin_descriptor& d, std::string path);
  ~LoadedPlugin();
  LoadedPlugin(const LoadedPlugin&) = delete;
  LoadedPlugin& operator=(const LoadedPlugin&) = delete;
  /// The descriptor as this host reads it (a copy: fields of an older minor are zero).
  const fdi_plugin_descriptor& descriptor() const { return *desc_; }
  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }

 private:
  void* handle_;
  std::unique_ptr<fdi_plugin_descriptor> desc_;  // a copy, host-sized
  std::string path_;
  std::string name_;
};

/// Directories searched, in order: fdi::paths::plugin_dirs() ($FDI_PLUGIN_PATH, then lib/fdi/plugins
/// beside the running executable's prefix).
std::vector<std::string> plugin_search_dirs();
/// The file a plugin called `name` lives in: fdi_strategy_<name>.so.
std::string plugin_file_name(const std::string& name);

/// Loads (or returns the already-loaded) plugin by strategy name. Throws PluginError.
std::shared_ptr<LoadedPlugin> load_plugin(const std::string& name);
/// Loads a plugin from an explicit path (tests, tools). Throws PluginError.
std::shared_ptr<LoadedPlugin> load_plugin_file(const std::string& path, const std::string& expected_name = "");

/// One strategy instance made by a plugin and initialised for a group.
class PluginStrategy final : public IsolationStrategy {
 public:
  /// create + initialize; throws PluginError naming plugin, path and the plugin's message.
  PluginStrategy(std::shared_ptr<LoadedPlugin> plugin, const GroupModel& group);
  ~PluginStrategy() override;
  bool evaluate(const IsolationEpoch& epoch, IsolationOutput& out, std::string& error) override;
  void reset() override;
  const std::string& name() const override { return plugin_->name(); }
  bool owns_detection() const override;
  bool report(CalibrationReport& out) override;

 private:
  std::shared_ptr<LoadedPlugin> plugin_;
  fdi_strategy* instance_ = nullptr;
  int n_main_ = 0;
};

/// A factory making one PluginStrategy per call for `group` (its isolation.plugin), loading
/// and checking the plugin (and one trial initialize) now. Throws PluginError.
StrategyFactory make_strategy_factory(const GroupModel& group);

}  // namespace fdi
