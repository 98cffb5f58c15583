#include "scenario_config.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>
#include <utility>

#include "fdi/sim_config/fault_config.hpp"
#include "fdi/sim_config/trajectory_config.hpp"

namespace fdi::config {

namespace {

BadSampleSpec::Kind bad_kind_from(const Node& k) {
  const std::string v = k.text();
  using K = BadSampleSpec::Kind;
  static const std::vector<std::pair<std::string, K>> kinds{
      {"nan", K::nan}, {"pos_inf", K::pos_inf}, {"neg_inf", K::neg_inf}, {"beyond_range", K::beyond_range},
      {"duplicate_epoch", K::duplicate_epoch}, {"old_epoch", K::old_epoch}, {"unknown_channel", K::unknown_channel},
      {"wrong_group", K::wrong_group}, {"unknown_unit", K::unknown_unit}};
  std::string list;
  for (const auto& [name, kind] : kinds) {
    if (name == v) return kind;
    list += (list.empty() ? "" : ", ") + name;
  }
  k.fail("unknown bad-sample kind '" + v + "' (expected one of: " + list + ")");
}

/// The unit an entry names: one of the group's unit names, or its 1-based index.
int unit_from(const Node& u, const GroupModel& g) {
  const std::string v = u.text();
  std::string names;
  for (std::size_t i = 0; i < g.units.size(); ++i) {
    if (g.units[i].name == v) return static_cast<int>(i);
    names += (names.empty() ? "" : ", ") + g.units[i].name;
  }
  if (g.units.empty()) u.fail("the group has no 3-axis units");
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (end != v.c_str() && *end == '\0' && n >= 1 && n <= static_cast<long>(g.units.size())) return static_cast<int>(n - 1);
  u.fail("unknown unit '" + v + "' (expected one of: " + names + ", or 1.." + std::to_string(g.units.size()) + ")");
}

int axis_from(const Node& a) {
  const std::string v = a.text();
  if (v == "x") return 0;
  if (v == "y") return 1;
  if (v == "z") return 2;
  a.fail("unknown axis '" + v + "' (expected x, y or z)");
}

/// A scalar as YAML text that reads back as the same text: plain when that is safe, else quoted.
std::string yaml_scalar(const std::string& text) {
  bool plain = !text.empty() && text != "null" && text != "Null" && text != "NULL";
  for (char ch : text)
    plain = plain && ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                      ch == '.' || ch == '+' || ch == '-');
  if (plain) return text;
  std::string q = "\"";
  for (char ch : text) {
    if (ch == '"' || ch == '\\') q += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) {
      static const char* hex = "0123456789abcdef";
      q += "\\x";
      q += hex[(ch >> 4) & 0xf];
      q += hex[ch & 0xf];
      continue;
    }
    q += ch;
  }
  return q + "\"";
}

/// A fault entry that names its channel by `unit` (and `axis`), read for one channel. The fault
/// schema (fdi::config::fault_entry_from) reads `channel`: it is given a copy of the entry with
/// `channel` where `unit` was, each key on its own line, so that its messages name the
/// scenario's file, line and key as for any entry.
FaultSpec fault_on_channel(const Node& f, int channel, int channels, double duration_s) {
  std::string text;
  int line = 1;
  bool first = true;
  for (const KeyRef& k : f.keys()) {
    if (k.name == "axis") continue;
    std::string entry;
    if (k.name == "unit") {
      entry = "channel: " + std::to_string(channel + 1);
    } else {
      const Node v = f.at(k.name);
      if (!v.is_scalar()) v.fail("expected a number or a text value");
      entry = yaml_scalar(k.name) + ": " + yaml_scalar(v.text());
    }
    for (; line < k.line; ++line) text += '\n';
    text += (first ? "{" : ", ") + entry;
    first = false;
  }
  text += "}\n";
  try {
    return fault_entry_from(Document::parse(text, f.source().file, f.source().dir).root(), channels, duration_s, "scenario");
  } catch (const ConfigError& e) {
    // the copy has no parent keys: put the entry's in front of the key
    std::string prefix = e.file() + (e.line() > 0 ? ":" + std::to_string(e.line()) : "") + ": ";
    if (!e.key().empty()) prefix += "key '" + e.key() + "': ";
    std::string message = e.what();
    if (message.compare(0, prefix.size(), prefix) == 0) message = message.substr(prefix.size());
    throw ConfigError(e.file(), e.line(), e.key().empty() ? f.key() : f.key() + "." + e.key(), message);
  }
}

/// One `faults:` entry: on its `channel` (1-based over the group's channels), or on `unit`
/// (name or 1-based index) and `axis` (x, y, z), or on all three axes of `unit`.
std::vector<FaultSpec> faults_from(const Node& f, const GroupModel& g, int channels, double duration_s) {
  f.require_map();
  const auto unit = f.opt("unit");
  const auto axis = f.opt("axis");
  if (!unit) {
    if (axis) axis->fail("'axis' goes with 'unit' (or give the channel)");
    return {fault_entry_from(f, channels, duration_s, "scenario")};
  }
  if (f.has("channel")) f.at("channel").fail("give either channel or unit (and axis), not both");
  const int u = unit_from(*unit, g);
  const int first = g.units[static_cast<std::size_t>(u)].first_channel;
  std::vector<FaultSpec> out;
  if (axis) {
    out.push_back(fault_on_channel(f, first + axis_from(*axis), channels, duration_s));
  } else {
    for (int a = 0; a < 3; ++a) out.push_back(fault_on_channel(f, first + a, channels, duration_s));
  }
  return out;
}

/// `recording: {format, path}`: the recording's units are the group's, in order.
RecordingSpec recording_from(const Node& r, const Node& item, const GroupModel& g) {
  if (item.has("replay")) r.fail("give replay (a 3-axis log put on the group's geometry) or recording (one log per unit), not both");
  if (item.has("trajectory")) item.at("trajectory").fail("a group that replays a recording has no trajectory: the recording is its motion");
  r.allow_only({"format", "path"});
  RecordingSpec rs;
  rs.source = r.source().file + ":" + std::to_string(r.line());
  rs.format = recording::recording_format_ref(r.at("format"));
  const Node pc = r.at("path");
  rs.path = r.resolve(pc.text());
  std::error_code ec;
  if (!std::filesystem::exists(rs.path, ec)) pc.fail("recording '" + pc.text() + "' not found (looked for " + rs.path + ")");
  if (g.units.empty()) r.fail("the group has no 3-axis units to replay the recording's units on");
  if (g.single_axis_count() > 0 || g.helper_count > 0)
    r.fail("a recording holds 3-axis units only: the group's single-axis sensors would have no data");
  auto names = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  std::vector<std::string> rec_units, group_units;
  for (const auto& u : rs.format.units) rec_units.push_back(u.name);
  for (const auto& u : g.units) group_units.push_back(u.name);
  if (rec_units.size() != group_units.size())
    r.fail("the recording format '" + rs.format.name + "' has " + std::to_string(rec_units.size()) + " unit(s) (" +
           names(rec_units) + ") but the group " + std::to_string(group_units.size()) + " (" + names(group_units) +
           "): they are mapped in order, one to one");
  // the group's filters and detection run on its own rate: a recording on another grid would
  // be misread (0.1 % tolerates the Xsens DOT's 8333 us period against 120 Hz)
  if (std::abs(rs.format.sample_rate_hz - g.sample_rate_hz) > 1e-3 * g.sample_rate_hz)
    r.fail("the recording format '" + rs.format.name + "' samples at " + std::to_string(rs.format.sample_rate_hz) +
           " Hz, the group at " + std::to_string(g.sample_rate_hz) + " Hz");
  return rs;
}

/// `fleet: {count, id, first, digits, quantity, config, trajectory}`: `count` vehicles whose group
/// ids are `id` followed by the number first, first + 1, ... zero-padded to `digits` (default:
/// the last number's width), each with the same group; appended after the scenario's `groups`.
/// Each vehicle's noise comes from its own stream (the group's index in the scenario). The
/// entry is read as a group entry (its `id` the prefix), so its checks are the groups'.
void fleet_from(const Node& f, ScenarioConfig& s, std::set<std::string>& ids) {
  f.allow_only({"count", "id", "first", "digits", "quantity", "config", "trajectory"});
  const long count = f.at("count").integer(1, 10000);
  const long first = f.opt("first") ? f.at("first").integer(0, 1000000) : 1;
  const long last = first + count - 1;
  const int width = static_cast<int>(std::to_string(last).size());
  const int digits = f.opt("digits") ? static_cast<int>(f.at("digits").integer(width, 12)) : width;
  ScenarioGroup proto;
  proto.trajectory = s.trajectory;
  if (auto t = f.opt("trajectory")) proto.trajectory = trajectory_from(*t);
  std::set<std::string> scratch;  // the prefix is no group of its own
  const Node cfg = wire_group_from(f, scratch, proto);
  const Node idc = f.at("id");
  if (proto.id.size() + static_cast<std::size_t>(digits) > 31)
    idc.fail("the vehicles' ids ('" + proto.id + "' and " + std::to_string(digits) + " digits) would pass 31 characters");
  if (!s.groups.empty() && s.rate_hz == 0.0 && proto.group.sample_rate_hz != s.groups.front().group.sample_rate_hz)
    cfg.fail("all groups of a scenario share one sample rate (or set the scenario's rate_hz)");
  const std::string prefix = proto.id;
  for (long n = first; n <= last; ++n) {
    std::string number = std::to_string(n);
    number.insert(0, static_cast<std::size_t>(digits) - number.size(), '0');
    ScenarioGroup g = proto;
    g.id = prefix + number;
    if (!ids.insert(g.id).second) idc.fail("the fleet's group id '" + g.id + "' is also a group of the scenario");
    s.groups.push_back(std::move(g));
  }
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
    case K::unknown_unit: return "unknown_unit";
  }
  return "unknown";
}

ScenarioConfig scenario_from(const Node& c) {
  c.allow_only({"name", "duration_s", "real_time", "rate_hz", "start_delay_s", "seed", "trajectory", "groups", "fleet"});
  ScenarioConfig s;
  s.name = c.at("name").text();
  s.duration_s = c.at("duration_s").positive();
  if (auto r = c.opt("real_time")) s.real_time = r->boolean();
  if (auto r = c.opt("rate_hz")) s.rate_hz = r->positive();
  if (auto d = c.opt("start_delay_s")) s.start_delay_s = d->non_negative();
  if (auto sd = c.opt("seed")) s.seed = static_cast<std::uint64_t>(sd->integer(0, std::numeric_limits<long>::max()));
  if (auto t = c.opt("trajectory")) s.trajectory = trajectory_from(*t);
  const auto fleet = c.opt("fleet");
  const std::optional<Node> groups = fleet ? c.opt("groups") : std::optional<Node>(c.at("groups"));
  std::set<std::string> ids;
  for (const auto& item : groups ? groups->items() : std::vector<Node>{}) {
    item.allow_only({"id", "quantity", "config", "trajectory", "faults", "bad_samples", "replay", "recording", "wire"});
    ScenarioGroup g;
    g.trajectory = s.trajectory;
    if (auto t = item.opt("trajectory")) g.trajectory = trajectory_from(*t);
    const Node cfg = wire_group_from(item, ids, g);
    const int channels = static_cast<int>(g.group.h.rows()) + g.group.helper_count;
    if (!s.groups.empty() && s.rate_hz == 0.0 && g.group.sample_rate_hz != s.groups.front().group.sample_rate_hz)
      cfg.fail("all groups of a scenario share one sample rate (or set the scenario's rate_hz)");
    if (auto r = item.opt("recording")) {
      g.recording = recording_from(*r, item, g.group);
      g.wire = WireMode::unit;
    }
    if (auto w = item.opt("wire")) {
      const std::string v = w->text();
      if (v == "unit") g.wire = WireMode::unit;
      else if (v == "channel") g.wire = WireMode::channel;
      else w->fail("unknown wire mode '" + v + "' (expected unit: fdi/unit_sample per 3-axis unit, or channel: fdi/sample per channel)");
      if (g.wire == WireMode::unit && g.group.units.empty()) w->fail("wire: unit needs a group with 3-axis units");
    }
    if (auto fl = item.opt("faults"))
      for (const auto& f : fl->items())
        for (const FaultSpec& spec : faults_from(f, g.group, channels, s.duration_s)) g.faults.push_back(spec);
    if (auto bl = item.opt("bad_samples")) {
      for (const auto& b : bl->items()) {
        b.allow_only({"kind", "epoch", "channel"});
        BadSampleSpec bs;
        bs.kind = bad_kind_from(b.at("kind"));
        bs.epoch = b.at("epoch").integer(0, std::numeric_limits<long>::max());
        if (bs.kind == BadSampleSpec::Kind::unknown_unit) {
          if (g.wire != WireMode::unit) b.at("kind").fail("an unknown_unit sample goes with wire: unit (or a recording)");
          if (b.has("channel")) b.at("channel").fail("an unknown_unit sample has no channel (it carries unit 1's values)");
          g.bad_samples.push_back(bs);
          continue;
        }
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
  if (fleet) fleet_from(*fleet, s, ids);
  if (s.groups.empty()) (groups ? *groups : c).fail("a scenario needs at least one group");
  return s;
}

ScenarioConfig parse_scenario(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  return scenario_from(Document::parse(yaml, file, base_dir).top("scenario"));
}
ScenarioConfig load_scenario(const std::string& path) { return scenario_from(Document::load(path).top("scenario")); }

}  // namespace fdi::config
