// The engine's operator commands (docs/service.md, "Operator commands"): clear an isolation,
// recalibrate, switch the strategy. The shell decodes them and checks who sent them.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "fdi/model/hardware_signature.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/service/engine.hpp"

namespace fdi::service {

CommandOutcome Engine::execute(const CommandRequest& cmd, EngineOutput& out) {
  const int gi = group_index(cmd.group);
  if (gi < 0) {
    std::vector<std::string> ids;
    for (const auto& g : groups_) ids.push_back(g.cfg.id);
    return {false, fmt::format("unknown group '{}' (this service runs {})", cmd.group, fmt::join(ids, ", "))};
  }
  Group& g = groups_[static_cast<std::size_t>(gi)];
  switch (cmd.kind) {
    case CommandRequest::Kind::clear_isolation: return clear(g, static_cast<std::size_t>(gi), cmd.channel, out);
    case CommandRequest::Kind::recalibrate: return recalibrate(g);
    case CommandRequest::Kind::switch_strategy: return switch_strategy(g, cmd);
  }
  return {false, "unknown command"};
}

CommandOutcome Engine::clear(Group& g, std::size_t gi, int channel, EngineOutput& out) {
  const int mains = static_cast<int>(g.cfg.group.h.rows());
  if (channel < -1 || channel >= mains)
    return {false, fmt::format("channel_id {} is out of range (group {} has main channels 0..{}, or -1 for all)", channel,
                               g.cfg.id, mains - 1)};
  const std::vector<int>& isolated = g.mon->pipeline().output().isolated;
  if (isolated.empty()) return {false, fmt::format("nothing is isolated in group {}", g.cfg.id)};
  if (channel >= 0 && std::find(isolated.begin(), isolated.end(), channel) == isolated.end())
    return {false, fmt::format("channel_id {} is not isolated in group {} (isolated: {})", channel, g.cfg.id, fmt::join(isolated, ", "))};
  std::vector<std::string> names;
  for (int c : isolated)
    if (channel < 0 || c == channel)
      names.push_back(c < mains ? fmt::format("sensor {} (channel_id {})", c + 1, c) : std::string("the helper"));
  g.mon->clear_isolation(channel);
  g.restored = std::min(g.restored, g.mon->pipeline().output().isolated.size());
  std::string strategy_note;
  if (g.factory) {
    try {  // its internal state goes with the isolation it led to
      g.mon->replace_strategy(g.factory());
      g.calibration_published = false;
      strategy_note = fmt::format("; strategy {} re-created", g.mon->last_health().strategy);
    } catch (const PluginError& e) {
      strategy_note = fmt::format("; strategy reset (re-creating it failed: {})", e.what());
    }
  }
  note_isolations(g, gi, out);
  return {true, fmt::format("released {}{}; back in the estimate once its filter is warm", fmt::join(names, ", "), strategy_note)};
}

CommandOutcome Engine::recalibrate(Group& g) {
  CalibrationReport probe;
  if (!g.factory || !g.mon->calibration(probe))
    return {false, fmt::format("group {}'s strategy {} does not calibrate (it reports no calibration)", g.cfg.id,
                               g.factory ? g.mon->last_health().strategy : std::string("(none)"))};
  try {
    g.mon->replace_strategy(g.factory());
  } catch (const PluginError& e) {
    return {false, fmt::format("re-creating strategy failed, the running one stays: {}", e.what())};
  }
  g.calibration_published = false;  // "calibration none -> calibrating" again
  return {true, fmt::format("strategy {} re-created: calibration restarts", g.mon->last_health().strategy)};
}

CommandOutcome Engine::switch_strategy(Group& g, const CommandRequest& cmd) {
  const std::string running = g.factory ? g.mon->last_health().strategy : std::string("(none)");
  const std::string diff = describe_difference(signature_of(g.cfg.group), signature_of(cmd.switch_to));
  if (!diff.empty())
    return {false, fmt::format("{} describes other hardware than group {}: {}; strategy {} still running", cmd.switch_file, g.cfg.id,
                               diff, running)};
  if (cmd.switch_to.isolation.plugin.empty())
    return {false, fmt::format("{} names no isolation plugin; strategy {} still running", cmd.switch_file, running)};
  StrategyFactory factory;
  std::unique_ptr<IsolationStrategy> strategy;
  try {  // loaded and initialised beside the running one, which stays if this fails
    factory = make_strategy_factory(cmd.switch_to);
    strategy = factory();
  } catch (const PluginError& e) {
    return {false, fmt::format("strategy {} still running: {}", running, e.what())};  // first: the reply's reason is bounded
  }
  g.mon->replace_strategy(std::move(strategy));
  g.factory = std::move(factory);
  g.cfg.group.isolation = cmd.switch_to.isolation;
  g.calibration_published = false;
  return {true, fmt::format("strategy {} -> {} (from {}); isolations kept", running, g.mon->last_health().strategy, cmd.switch_file)};
}

}  // namespace fdi::service
