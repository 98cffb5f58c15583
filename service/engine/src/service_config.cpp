#include "fdi/service/service_config.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace fdi::config {

namespace {
/// A ROS 2 topic name as ROS 2 writes it ("/imu1/data", "imu1/data"): the DDS topic is "rt/"
/// and the name without its leading slash. Letters, digits, '_' and '/' between names.
std::string ros2_topic_from(const Node& n) {
  std::string t = n.text();
  if (!t.empty() && t.front() == '/') t.erase(0, 1);
  bool ok = !t.empty() && t.back() != '/' && t.find("//") == std::string::npos;
  for (char ch : t)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '/')) ok = false;
  if (!ok || std::isdigit(static_cast<unsigned char>(t.front())))
    n.fail("not a ROS 2 topic name '" + n.text() + "' (e.g. /imu1/data: names of letters, digits and '_', separated by '/')");
  return t;
}
}  // namespace

void group_inputs_from(const Node& item, const Node& cfg, std::map<std::string, Ros2TopicUse>& ros2_topics, ServiceGroup& g) {
  if (auto t = item.opt("timing")) {
    const std::string mode = t->text();
    if (mode != "epoch" && mode != "stamp") t->fail("unknown timing '" + mode + "' (expected epoch or stamp)");
    g.stamped = mode == "stamp";
  }
  if (auto r = item.opt("ros2_imu")) {
    r->allow_only({"qos", "topics"});
    if (auto t = item.opt("timing"); t && t->text() == "epoch")
      t->fail("units read from sensor_msgs/msg/Imu are placed by header.stamp: timing must be stamp");
    g.stamped = true;
    if (auto q = r->opt("qos")) {
      const std::string kind = q->text();
      if (kind != "sensor_data" && kind != "default") q->fail("unknown QoS profile '" + kind + "' (expected sensor_data or default)");
      g.ros2_imu_reliable = kind == "default";
    }
    const Node topics = r->at("topics");
    topics.require_map();
    g.ros2_imu_topics.assign(g.group.units.size(), std::string());
    for (const auto& k : topics.keys()) {
      const Node n = topics.at(k.name);
      std::size_t u = 0;
      while (u < g.group.units.size() && g.group.units[u].name != k.name) ++u;
      if (u == g.group.units.size()) {
        std::string names;
        for (const auto& unit : g.group.units) names += (names.empty() ? "" : ", ") + unit.name;
        n.fail("the group (" + cfg.text() + ") has no unit '" + k.name + "'" +
               (names.empty() ? std::string(": it has no 3-axis units") : " (its units: " + names + ")"));
      }
      g.ros2_imu_topics[u] = ros2_topic_from(n);
      // one message feeds a gyro unit (angular_velocity) and an accelerometer unit (linear_acceleration)
      auto [it, fresh] = ros2_topics.emplace(g.ros2_imu_topics[u], Ros2TopicUse{g.id, g.quantity, g.ros2_imu_reliable});
      if (fresh) continue;
      const Ros2TopicUse& other = it->second;
      if (other.group_id == g.id || other.quantity == g.quantity)
        n.fail("topic '" + n.text() + "' is read for another unit already" +
               (other.group_id == g.id ? std::string() : " (of group " + other.group_id + ", of the same quantity)"));
      if (other.reliable != g.ros2_imu_reliable)
        n.fail("topic '" + n.text() + "' is read by group " + other.group_id + " with another qos: one topic, one QoS");
      it->second.group_id = g.id;  // (a third group of either quantity is refused above)
      it->second.quantity = g.quantity;
    }
  }
  if (g.stamped && g.group.units.empty())
    item.fail("timing stamp needs a group of 3-axis units (" + cfg.text() + " has none): samples of single-axis sensors carry epochs");
  if (auto r = item.opt("retiming")) {
    r->allow_only({"max_gap_ms", "future_tolerance_ms"});
    if (!g.stamped) r->fail("retiming applies to timing: stamp only");
    if (auto m = r->opt("max_gap_ms")) g.max_gap_ms = m->integer(1, 60000);
    if (auto f = r->opt("future_tolerance_ms")) g.future_tolerance_ms = f->integer(0, 3600000);
  }
}

ServiceConfig service_from(const Node& c) {
  c.allow_only({"name", "domain_id", "log_level", "heartbeat_ms", "deadline_ms", "liveliness_lease_ms",
                "alignment", "groups", "security", "state_dir", "allow_unsecured_commands", "group_filter", "ownership_strength",
                "takeover_warmup_ms", "adopt_unsecured_isolations", "metrics", "ros2", "output_ownership"});
  ServiceConfig s;
  s.config_dir = c.source().dir;
  if (auto n = c.opt("name")) s.name = n->text();
  if (auto d = c.opt("domain_id")) s.domain_id = static_cast<int>(d->integer(0, 232));
  if (auto l = c.opt("log_level")) {
    s.log_level = l->text();
    static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error", "critical", "off"};
    if (!levels.count(s.log_level)) l->fail("unknown level '" + s.log_level + "' (expected trace, debug, info, warn, error, critical or off)");
  }
  if (auto h = c.opt("heartbeat_ms")) s.heartbeat_ms = h->integer(10, 3600000);
  if (auto d = c.opt("deadline_ms")) s.deadline_ms = d->integer(1, 3600000);
  if (auto l = c.opt("liveliness_lease_ms")) s.liveliness_lease_ms = l->integer(10, 3600000);
  if (auto a = c.opt("alignment")) {
    a->allow_only({"buffer_epochs", "timeout_ms", "max_ahead_epochs"});
    if (auto b = a->opt("buffer_epochs")) s.alignment.buffer_epochs = static_cast<int>(b->integer(1, 100000));
    if (auto t = a->opt("timeout_ms")) s.alignment.timeout_ns = t->integer(0, 3600000) * 1'000'000;
    if (auto m = a->opt("max_ahead_epochs")) s.alignment.max_ahead_epochs = m->integer(1, 1000000000);
  }
  s.alignment.stale_ns = s.deadline_ms * 1'000'000;
  const Node groups = c.at("groups");
  std::set<std::string> ids;
  std::map<std::string, Ros2TopicUse> ros2_topics;
  std::vector<std::pair<std::size_t, Node>> pairings;  // (gyro group, its paired_accelerometers node)
  for (const auto& item : groups.items()) {
    item.allow_only({"id", "quantity", "config", "timing", "retiming", "ros2_imu", "paired_accelerometers"});
    ServiceGroup g;
    const Node cfg = wire_group_from(item, ids, g);
    g.source = item.source().file + ":" + std::to_string(item.line());
    group_inputs_from(item, cfg, ros2_topics, g);
    if (auto p = item.opt("paired_accelerometers")) {
      if (g.quantity != Quantity::angular_rate) p->fail("paired_accelerometers belongs to a gyro group (quantity angular_rate)");
      pairings.emplace_back(s.groups.size(), *p);
    }
    s.groups.push_back(std::move(g));
  }
  if (s.groups.empty()) groups.fail("the service needs at least one group");
  for (const auto& [gi, p] : pairings) {
    std::size_t a = 0;
    while (a < s.groups.size() && s.groups[a].id != p.text()) ++a;
    if (a == s.groups.size()) p.fail("no group '" + p.text() + "' in this config");
    if (s.groups[a].quantity != Quantity::specific_force)
      p.fail("group '" + p.text() + "' is not an accelerometer group (quantity specific_force)");
    s.groups[gi].paired_accelerometers = static_cast<int>(a);
  }
  if (auto sec = c.opt("security")) s.security = security_value(*sec);
  if (auto d = c.opt("state_dir")) {
    if (d->text().empty()) d->fail("an empty state directory");
    s.state_dir = d->resolve(d->text());
  }
  if (auto a = c.opt("allow_unsecured_commands")) s.allow_unsecured_commands = a->boolean();
  if (auto f = c.opt("group_filter")) s.group_filter = f->boolean();
  if (auto m = c.opt("metrics")) {  // the Prometheus endpoint (docs/service.md, "Metrics")
    m->allow_only({"listen"});
    const Node l = m->at("listen");
    s.metrics_listen = l.text();
    if (const std::string why = listen_address_problem(s.metrics_listen); !why.empty()) l.fail(why);
  }
  if (auto o = c.opt("ownership_strength")) s.ownership_strength = static_cast<std::uint32_t>(o->integer(0, 2147483647));
  if (auto o = c.opt("output_ownership")) {
    const std::string kind = o->text();
    if (kind != "shared" && kind != "exclusive") o->fail("unknown ownership '" + kind + "' (expected shared or exclusive)");
    s.exclusive_outputs = kind == "exclusive";
  }
  if (auto w = c.opt("takeover_warmup_ms")) s.takeover_warmup_ms = w->integer(0, 600000);
  if (auto a = c.opt("adopt_unsecured_isolations")) s.adopt_unsecured_isolations = a->boolean();
  if (auto r = c.opt("ros2")) {  // ROS 2 outputs beside the native topics (docs/ros2.md)
    r->allow_only({"diagnostics", "imu", "health", "calibration", "frame_id"});
    if (auto d = r->opt("diagnostics")) s.ros2_diagnostics = d->boolean();
    if (auto i = r->opt("imu")) s.ros2_imu = i->boolean();
    if (auto h = r->opt("health")) s.ros2_health = h->boolean();
    if (auto k = r->opt("calibration")) s.ros2_calibration = k->boolean();
    if (auto f = r->opt("frame_id")) {
      s.ros2_frame_id = f->text();
      if (s.ros2_frame_id.empty()) f->fail("an empty frame id");
    }
  }
  return s;
}

std::string listen_address_problem(const std::string& address) {
  const std::string expected = "expected IPV4:PORT, e.g. 127.0.0.1:9464 (0.0.0.0: every interface; port 0: any free one)";
  const auto colon = address.rfind(':');
  if (colon == std::string::npos) return "'" + address + "' has no port: " + expected;
  const std::string host = address.substr(0, colon), port = address.substr(colon + 1);
  int parts = 0;
  std::size_t i = 0;
  while (i <= host.size()) {
    const std::size_t dot = std::min(host.find('.', i), host.size());
    const std::string octet = host.substr(i, dot - i);
    if (octet.empty() || octet.size() > 3 || octet.find_first_not_of("0123456789") != std::string::npos || std::stoi(octet) > 255)
      return "'" + host + "' is not an IPv4 address: " + expected;
    ++parts;
    i = dot + 1;
  }
  if (parts != 4) return "'" + host + "' is not an IPv4 address: " + expected;
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos || std::stol(port) > 65535)
    return "port '" + port + "' is not 0..65535: " + expected;
  return {};
}

ServiceConfig parse_service(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  return service_from(Document::parse(yaml, file, base_dir).top("service"));
}
ServiceConfig load_service(const std::string& path) { return service_from(Document::load(path).top("service")); }

}  // namespace fdi::config
