#include "experiment_config.hpp"

#include <limits>

#include "fdi/config/trajectory_config.hpp"

namespace fdi::config {

ExperimentConfig experiment_from(const Node& c) {
  c.allow_only({"name", "group", "protocol", "runs", "seed", "duration_s", "trajectory", "tau_deg_s", "fault"});
  ExperimentConfig e;
  e.name = c.at("name").text();
  const Node gref = c.at("group");
  e.group = group_ref(gref);
  const Node proto = c.at("protocol");
  const std::string p = proto.text();
  if (p == "false_alarm") e.protocol = Protocol::false_alarm;
  else if (p == "detection") e.protocol = Protocol::detection;
  else if (p == "isolation") e.protocol = Protocol::isolation;
  else proto.fail("unknown protocol '" + p + "' (expected false_alarm, detection or isolation)");
  if (e.protocol == Protocol::isolation && e.group.isolation.plugin.empty())
    gref.fail("an isolation experiment needs a group with an 'isolation: {plugin: ...}' section");
  if (auto r = c.opt("runs")) e.runs = r->integer(1, 10000000);
  if (auto s = c.opt("seed")) e.seed = static_cast<std::uint64_t>(s->integer(0, std::numeric_limits<long>::max()));
  e.duration_s = c.at("duration_s").positive();
  if (auto t = c.opt("trajectory")) e.trajectory = trajectory_from(*t);
  if (auto t = c.opt("tau_deg_s")) {
    e.taus_deg_s = t->numbers();
    for (double v : e.taus_deg_s)
      if (!(v > 0.0)) t->fail("every tolerance must be > 0");
  } else {
    e.taus_deg_s = {e.group.tau_deg_s};
  }
  const auto fault = c.opt("fault");
  if (e.protocol == Protocol::false_alarm && fault) fault->fail("a false_alarm experiment has no fault");
  if (e.protocol != Protocol::false_alarm) {
    if (!fault) c.at("fault");  // throws "missing required key"
    const FaultSpec spec = fault_entry_from(*fault, static_cast<int>(e.group.h.rows()) + e.group.helper_count, e.duration_s, "run",
                                            &e.sweep_parameter, &e.sweep_values);
    if (spec.channel >= e.group.h.rows() && e.protocol != Protocol::isolation)
      fault->at("channel").fail("a fault in a helper channel (the aux sensor or a cluster member) needs protocol: isolation");
    e.fault = spec;
  }
  return e;
}

ExperimentConfig parse_experiment(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  return experiment_from(Document::parse(yaml, file, base_dir).top("experiment"));
}
ExperimentConfig load_experiment(const std::string& path) { return experiment_from(Document::load(path).top("experiment")); }

}  // namespace fdi::config
