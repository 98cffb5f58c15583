#include "scenario_config.hpp"

#include <filesystem>
#include <limits>
#include <set>
#include <utility>

#include "fdi/config/fault_config.hpp"
#include "fdi/config/trajectory_config.hpp"

namespace fdi::config {

namespace {

BadSampleSpec::Kind bad_kind_from(const Node& k) {
  const std::string v = k.text();
  using K = BadSampleSpec::Kind;
  static const std::vector<std::pair<std::string, K>> kinds{
      {"nan", K::nan}, {"pos_inf", K::pos_inf}, {"neg_inf", K::neg_inf}, {"beyond_range", K::beyond_range},
      {"duplicate_epoch", K::duplicate_epoch}, {"old_epoch", K::old_epoch}, {"unknown_channel", K::unknown_channel},
      {"wrong_group", K::wrong_group}};
  std::string list;
  for (const auto& [name, kind] : kinds) {
    if (name == v) return kind;
    list += (list.empty() ? "" : ", ") + name;
  }
  k.fail("unknown bad-sample kind '" + v + "' (expected one of: " + list + ")");
}

}  // namespace

const char* to_string(BadSampleSpec::Kind k) {
  using K = BadSampleSpec::Kind;
  switch (k) {
    case K::nan: return "nan";
    case K::pos_inf: return "pos_inf";
    case K::neg_inf: return "neg_inf";
    case K::beyond_range: return "beyond_range";
    case K::duplicate_epoch: return "duplicate_epoch";
    case K::old_epoch: return "old_epoch";
    case K::unknown_channel: return "unknown_channel";
    case K::wrong_group: return "wrong_group";
  }
  return "unknown";
}

ScenarioConfig scenario_from(const Node& c) {
  c.allow_only({"name", "duration_s", "real_time", "rate_hz", "start_delay_s", "seed", "trajectory", "groups"});
  ScenarioConfig s;
  s.name = c.at("name").text();
  s.duration_s = c.at("duration_s").positive();
  if (auto r = c.opt("real_time")) s.real_time = r->boolean();
  if (auto r = c.opt("rate_hz")) s.rate_hz = r->positive();
  if (auto d = c.opt("start_delay_s")) s.start_delay_s = d->non_negative();
  if (auto sd = c.opt("seed")) s.seed = static_cast<std::uint64_t>(sd->integer(0, std::numeric_limits<long>::max()));
  if (auto t = c.opt("trajectory")) s.trajectory = trajectory_from(*t);
  const Node groups = c.at("groups");
  std::set<std::string> ids;
  for (const auto& item : groups.items()) {
    item.allow_only({"id", "quantity", "config", "trajectory", "faults", "bad_samples", "replay"});
    ScenarioGroup g;
    g.trajectory = s.trajectory;
    if (auto t = item.opt("trajectory")) g.trajectory = trajectory_from(*t);
    const Node cfg = wire_group_from(item, ids, g);
    const int channels = static_cast<int>(g.group.h.rows()) + g.group.helper_count;
    if (!s.groups.empty() && s.rate_hz == 0.0 && g.group.sample_rate_hz != s.groups.front().group.sample_rate_hz)
      cfg.fail("all groups of a scenario share one sample rate (or set the scenario's rate_hz)");
    if (auto fl = item.opt("faults"))
      for (const auto& f : fl->items()) g.faults.push_back(fault_entry_from(f, channels, s.duration_s, "scenario"));
    if (auto bl = item.opt("bad_samples")) {
      for (const auto& b : bl->items()) {
        b.allow_only({"kind", "epoch", "channel"});
        BadSampleSpec bs;
        bs.kind = bad_kind_from(b.at("kind"));
        bs.epoch = b.at("epoch").integer(0, std::numeric_limits<long>::max());
        bs.channel = static_cast<int>(b.at("channel").integer(1, channels)) - 1;
        if (bs.kind == BadSampleSpec::Kind::old_epoch && bs.epoch < 60)
          b.at("epoch").fail("an old_epoch sample needs epoch >= 60 (it repeats epoch - 50 after it was processed)");
        g.bad_samples.push_back(bs);
      }
    }
    if (auto r = item.opt("replay")) {
      r->allow_only({"file", "columns", "scale", "log_noise_sigma"});
      ReplaySpec rs;
      const Node fc = r->at("file");
      rs.file = c.resolve(fc.text());
      std::error_code ec;
      if (!std::filesystem::exists(rs.file, ec)) fc.fail("replay log '" + fc.text() + "' not found (looked for " + rs.file + ")");
      if (auto col = r->opt("columns")) {
        rs.columns.clear();
        for (const auto& v : col->items()) rs.columns.push_back(static_cast<int>(v.integer(0, 1000)));
        if (rs.columns.size() != 3) col->fail("expected the 0-based columns of x, y and z");
      }
      if (auto sc = r->opt("scale")) rs.scale = sc->number();
      if (auto n = r->opt("log_noise_sigma")) rs.log_noise_sigma = n->non_negative();
      g.replay = rs;
    }
    s.groups.push_back(std::move(g));
  }
  if (s.groups.empty()) groups.fail("a scenario needs at least one group");
  return s;
}

ScenarioConfig parse_scenario(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  return scenario_from(Document::parse(yaml, file, base_dir).top("scenario"));
}
ScenarioConfig load_scenario(const std::string& path) { return scenario_from(Document::load(path).top("scenario")); }

}  // namespace fdi::config
