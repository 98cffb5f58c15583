#include "validate_config.hpp"

#include <optional>
#include <vector>

#include "attitude_config.hpp"
#include "experiment_config.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/service/service_config.hpp"
#include "scenario_config.hpp"

namespace fdi::config {

const char* to_string(FileKind kind) {
  switch (kind) {
    case FileKind::sensor_model: return "sensor_model";
    case FileKind::group: return "group";
    case FileKind::experiment: return "experiment";
    case FileKind::service: return "service";
    case FileKind::scenario: return "scenario";
    case FileKind::recording_format: return "recording_format";
    case FileKind::attitude_study: return "attitude_study";
  }
  return "unknown";
}

FileKind validate_file(const std::string& path) {
  const Document doc = Document::load(path);
  const Node root = doc.root();
  const std::vector<KeyRef> keys = root.keys();
  if (keys.size() != 1)
    root.fail("a config file holds exactly one top-level key: sensor_model, group, experiment, service, scenario, recording_format or attitude_study");
  const std::string& kind = keys.front().name;
  const Node c = root.at(kind);
  if (kind == "sensor_model") {
    sensor_model_from(c);
    return FileKind::sensor_model;
  }
  // Loads the plugin a group names and runs its initialize; failures point at `where`, or,
  // when the plugin names one of its own settings ("key 'eps_deg_s': ...") and `iso` (the
  // isolation subtree of this file) has it, at that setting.
  auto check_plugin = [&](const GroupModel& g, const Node& where, const std::optional<Node>& iso = std::nullopt) {
    if (g.isolation.plugin.empty()) return;
    try {
      make_strategy_factory(g);
    } catch (const PluginError& e) {
      const std::string& name = e.setting();
      if (iso && !name.empty() && name != "plugin" && name.find('.') == std::string::npos)
        if (auto k = iso->opt(name)) throw ConfigError(path, k->line(), k->key(), e.what());
      throw ConfigError(path, where.line(), where.key(), e.what());
    }
  };
  if (kind == "group") {
    const GroupModel g = group_from(c);
    if (!g.isolation.plugin.empty()) check_plugin(g, c.at("isolation").at("plugin"), c.opt("isolation"));
    return FileKind::group;
  }
  if (kind == "experiment") {
    const ExperimentConfig e = experiment_from(c);
    check_plugin(e.group, c.at("group"));
    return FileKind::experiment;
  }
  if (kind == "service") {
    const ServiceConfig sc = service_from(c);
    const auto items = c.at("groups").items();
    for (std::size_t i = 0; i < sc.groups.size(); ++i) check_plugin(sc.groups[i].group, items[i].at("config"));
    return FileKind::service;
  }
  if (kind == "scenario") {
    scenario_from(c);
    return FileKind::scenario;
  }
  if (kind == "recording_format") {
    recording::recording_format_from(c);
    return FileKind::recording_format;
  }
  if (kind == "attitude_study") {
    const AttitudeStudy st = attitude_study_from(c);
    check_plugin(st.group, c.at("group"));
    return FileKind::attitude_study;
  }
  throw ConfigError(path, keys.front().line, kind,
                    "unknown top-level key (expected sensor_model, group, experiment, service, scenario, recording_format or attitude_study)");
}

}  // namespace fdi::config
