#include "fdi/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "fdi/model/error.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/model/units.hpp"

namespace fdi::config {

namespace fs = std::filesystem;

ConfigError::ConfigError(std::string file, int line, std::string key, const std::string& message)
    : std::runtime_error([&] {
        std::ostringstream os;
        os << file;
        if (line > 0) os << ':' << line;
        os << ": ";
        if (!key.empty()) os << "key '" << key << "': ";
        os << message;
        return os.str();
      }()),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

const char* to_string(FileKind kind) {
  switch (kind) {
    case FileKind::sensor_model: return "sensor_model";
    case FileKind::group: return "group";
    case FileKind::experiment: return "experiment";
    case FileKind::service: return "service";
    case FileKind::scenario: return "scenario";
  }
  return "unknown";
}

namespace {

struct Source {
  std::string file;
  std::string dir;
};

std::string join_key(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

/// A YAML node with the file and dotted key it came from, so every error can name them.
class Cursor {
 public:
  Cursor(YAML::Node node, std::string key, const Source* src, int fallback_line)
      : node_(std::move(node)), key_(std::move(key)), src_(src), fallback_line_(fallback_line) {}

  int line() const {
    const YAML::Mark m = node_.Mark();
    return m.line >= 0 ? m.line + 1 : fallback_line_;
  }
  const std::string& key() const { return key_; }
  const Source& source() const { return *src_; }
  const YAML::Node& node() const { return node_; }

  [[noreturn]] void fail(const std::string& message) const {
    throw ConfigError(src_->file, line(), key_, message);
  }

  bool is_map() const { return node_.IsMap(); }
  bool is_seq() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }

  void require_map() const {
    if (!node_.IsMap()) fail("expected a mapping of keys to values");
  }

  /// Rejects keys not in `allowed` and duplicated keys, naming the offending key's line.
  void allow_only(const std::set<std::string>& allowed) const {
    require_map();
    std::set<std::string> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const YAML::Mark m = it->first.Mark();
      const int ln = m.line >= 0 ? m.line + 1 : line();
      if (!it->first.IsScalar()) throw ConfigError(src_->file, ln, key_, "keys must be plain names");
      const std::string name = it->first.Scalar();
      if (!seen.insert(name).second)
        throw ConfigError(src_->file, ln, join_key(key_, name), "duplicate key");
      if (!allowed.count(name)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw ConfigError(src_->file, ln, join_key(key_, name), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  bool has(const std::string& name) const { return node_.IsMap() && node_[name].IsDefined(); }

  std::optional<Cursor> opt(const std::string& name) const {
    require_map();
    YAML::Node child = node_[name];
    if (!child.IsDefined()) return std::nullopt;
    Cursor c(child, join_key(key_, name), src_, line());
    if (child.IsNull()) c.fail("has no value");
    return c;
  }

  Cursor at(const std::string& name) const {
    auto c = opt(name);
    if (!c) throw ConfigError(src_->file, line(), join_key(key_, name), "missing required key");
    return *c;
  }

  std::string text() const {
    if (!node_.IsScalar()) fail("expected a text value");
    return node_.Scalar();
  }

  double number() const {
    if (!node_.IsScalar()) fail("expected a number");
    double v = 0.0;
    try {
      v = node_.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + node_.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail("must be a finite number");
    return v;
  }

  double non_negative() const {
    const double v = number();
    if (v < 0.0) fail("must be >= 0, got " + node_.Scalar());
    return v;
  }

  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be > 0, got " + node_.Scalar());
    return v;
  }

  long integer(long lo, long hi) const {
    if (!node_.IsScalar()) fail("expected a whole number");
    long long v = 0;
    try {
      v = node_.as<long long>();
    } catch (const YAML::Exception&) {
      fail("expected a whole number, got '" + node_.Scalar() + "'");
    }
    if (v < lo || v > hi) fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi));
    return static_cast<long>(v);
  }

  std::vector<Cursor> items() const {
    if (!node_.IsSequence()) fail("expected a list");
    std::vector<Cursor> out;
    for (std::size_t i = 0; i < node_.size(); ++i)
      out.emplace_back(node_[i], key_ + "[" + std::to_string(i) + "]", src_, line());
    return out;
  }

  /// A number or a list of numbers.
  std::vector<double> numbers() const {
    if (node_.IsScalar()) return {number()};
    std::vector<double> out;
    for (const auto& c : items()) out.push_back(c.number());
    if (out.empty()) fail("the list is empty");
    return out;
  }

 private:
  YAML::Node node_;
  std::string key_;
  const Source* src_;
  int fallback_line_;
};

YAML::Node load_text(const std::string& yaml, const std::string& file) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, 0, "", std::string("malformed YAML: ") + e.what());
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ConfigError(path, 0, "", "is a directory, not a config file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", "cannot open file (missing or unreadable)");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string dir_of(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

/// The single top-level key of a file, which must be `expected` (or any known kind if empty).
Cursor top(const YAML::Node& root, const Source& src, const std::string& expected) {
  Cursor c(root, "", &src, 1);
  if (!root.IsMap() || root.size() != 1) {
    c.fail(expected.empty() ? "a config file holds exactly one top-level key: sensor_model, group, experiment, service or scenario"
                            : "a " + expected + " file holds exactly one top-level key '" + expected + "'");
  }
  const std::string name = root.begin()->first.Scalar();
  if (!expected.empty() && name != expected) {
    throw ConfigError(src.file, root.begin()->first.Mark().line + 1, name,
                      "unexpected top-level key; this file must be a '" + expected + "' file");
  }
  return c.at(name);
}

std::string resolve(const Source& src, const std::string& rel) {
  const fs::path p(rel);
  return p.is_absolute() ? rel : (fs::path(src.dir) / p).lexically_normal().string();
}

/// A sigma given with one unit suffix: `<base>_deg_h` or `<base>_deg_s` (gyros) or
/// `<base>_m_s2` (accelerometers), exactly one.
double sigma_deg_s(const Cursor& c, const std::string& base, bool required) {
  const bool h = c.has(base + "_deg_h");
  const bool s = c.has(base + "_deg_s");
  const bool a = c.has(base + "_m_s2");
  if (int(h) + int(s) + int(a) > 1)
    c.at(base + (a ? "_m_s2" : "_deg_s")).fail("give one of " + base + "_deg_h, " + base + "_deg_s or " + base + "_m_s2");
  if (h) return units::deg_h_to_deg_s(c.at(base + "_deg_h").non_negative());
  if (s) return c.at(base + "_deg_s").non_negative();
  if (a) return c.at(base + "_m_s2").non_negative();
  if (required)
    throw ConfigError(c.source().file, c.line(), join_key(c.key(), base + "_deg_h"),
                      "missing required key (or " + base + "_deg_s, or " + base + "_m_s2 for an accelerometer)");
  return 0.0;
}

SensorSpec sensor_from(const Cursor& c) {
  c.allow_only({"name", "price_usd", "bias_initial_sigma_deg_h", "bias_initial_sigma_deg_s", "noise_sigma_deg_h",
                "noise_sigma_deg_s", "bias_rw_sigma_deg_h", "bias_rw_sigma_deg_s", "range_deg_s",
                "misalignment_sigma_mrad", "bias_initial_sigma_m_s2", "noise_sigma_m_s2", "bias_rw_sigma_m_s2",
                "range_m_s2"});
  SensorSpec s;
  s.name = c.at("name").text();
  if (auto p = c.opt("price_usd")) s.price_usd = p->non_negative();
  s.bias_initial_sigma_deg_s = sigma_deg_s(c, "bias_initial_sigma", true);
  s.noise_sigma_deg_s = sigma_deg_s(c, "noise_sigma", true);
  s.bias_rw_sigma_deg_s = sigma_deg_s(c, "bias_rw_sigma", true);
  const bool accel = c.has("range_m_s2");
  if (accel && c.has("range_deg_s")) c.at("range_m_s2").fail("give either range_deg_s (gyro) or range_m_s2 (accelerometer)");
  s.range_deg_s = c.at(accel ? "range_m_s2" : "range_deg_s").positive();
  s.unit = accel ? "m_s2" : "deg_s";
  for (const char* base : {"bias_initial_sigma", "noise_sigma", "bias_rw_sigma"}) {
    const bool is_accel_key = c.has(std::string(base) + "_m_s2");
    const bool is_gyro_key = c.has(std::string(base) + "_deg_h") || c.has(std::string(base) + "_deg_s");
    if ((accel && is_gyro_key) || (!accel && is_accel_key))
      c.at(std::string(base) + (is_accel_key ? "_m_s2" : (c.has(std::string(base) + "_deg_h") ? "_deg_h" : "_deg_s")))
          .fail(std::string("mixes units: an accelerometer (range_m_s2) takes *_m_s2 keys, a gyro (range_deg_s) *_deg_h/*_deg_s"));
  }
  if (auto m = c.opt("misalignment_sigma_mrad")) s.misalignment_sigma_rad = m->non_negative() * 1e-3;
  return s;
}

SensorSpec sensor_model_from_file(const std::string& path) {
  const std::string text = read_file(path);
  Source src{path, dir_of(path)};
  const YAML::Node root = load_text(text, path);
  return sensor_from(top(root, src, "sensor_model"));
}

/// A key that is either a path to a file of `kind` or the same mapping inline.
template <class T>
T file_or_inline(const Cursor& c, const char* kind, T (*from_map)(const Cursor&), T (*from_file)(const std::string&)) {
  if (c.is_map()) return from_map(c);
  const std::string rel = c.text();
  const std::string path = resolve(c.source(), rel);
  std::error_code ec;
  if (!fs::exists(path, ec)) c.fail(std::string(kind) + " file '" + rel + "' not found (looked for " + path + ")");
  return from_file(path);
}

/// `model:` is either a path to a sensor-model file or an inline sensor_model mapping.
SensorSpec model_ref(const Cursor& c) { return file_or_inline(c, "sensor model", sensor_from, sensor_model_from_file); }

MatrixX3 geometry_from(const Cursor& c) {
  c.allow_only({"preset", "n", "rows"});
  MatrixX3 h;
  const bool has_preset = c.has("preset");
  const bool has_rows = c.has("rows");
  if (has_preset == has_rows) c.fail("give exactly one of 'preset' or 'rows'");
  if (has_rows) {
    const auto rows = c.at("rows").items();
    h.resize(static_cast<long>(rows.size()), 3);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto v = rows[i].items();
      if (v.size() != 3) rows[i].fail("each row holds 3 direction cosines");
      for (int j = 0; j < 3; ++j) h(static_cast<long>(i), j) = v[j].number();
    }
    if (c.has("n")) c.at("n").fail("'n' goes with a cone preset, not with explicit rows");
  } else {
    const Cursor p = c.at("preset");
    const std::string name = p.text();
    const bool cone = name == "class_i_cone" || name == "class_ii_cone";
    if (cone) {
      const long n = c.at("n").integer(name == "class_i_cone" ? 3 : 4, 32);
      h = name == "class_i_cone" ? class_i_cone(static_cast<int>(n)) : class_ii_cone(static_cast<int>(n));
    } else {
      if (c.has("n")) c.at("n").fail("'n' applies only to class_i_cone and class_ii_cone");
      if (name == "tetrahedral") h = tetrahedral();
      else if (name == "orthogonal_plus_skew") h = orthogonal_plus_skew();
      else p.fail("unknown preset '" + name + "' (expected tetrahedral, class_i_cone, class_ii_cone, orthogonal_plus_skew)");
    }
  }
  const auto problems = geometry_problems(h);
  if (!problems.empty()) c.fail(problems.front().message);
  return h;
}

FilterSpec filters_from(const Cursor& c) {
  c.allow_only({"median_window", "median_z_limit", "wma_half_width"});
  FilterSpec f;
  if (auto w = c.opt("median_window")) {
    f.median_window = static_cast<int>(w->integer(1, 63));
    if (f.median_window % 2 == 0) w->fail("the median window must be odd");
  }
  if (auto z = c.opt("median_z_limit")) f.median_z_limit = z->non_negative();
  if (auto m = c.opt("wma_half_width")) f.wma_half_width = static_cast<int>(m->integer(0, 1000));
  return f;
}

/// The isolation subtree minus 'plugin', as dotted key -> scalar text, for the plugin; with
/// each setting's "file:line", for the host's messages.
void flatten_params(const YAML::Node& n, const std::string& prefix, const std::string& file, int line,
                    IsolationConfig& out) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (prefix.empty() && k == "plugin") continue;
      flatten_params(it->second, join_key(prefix, k), file, it->first.Mark().line + 1, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      flatten_params(n[i], prefix + "[" + std::to_string(i) + "]", file, n[i].Mark().line + 1, out);
  } else if (n.IsScalar()) {
    out.params.emplace_back(prefix, n.Scalar());
    out.param_sources.push_back(file + ":" + std::to_string(line));
  }
}

GroupModel group_from(const Cursor& c) {
  c.allow_only({"name", "sample_rate_hz", "geometry", "sensors", "filters", "detection", "helper", "isolation"});
  GroupModel g;
  g.name = c.at("name").text();
  if (auto r = c.opt("sample_rate_hz")) g.sample_rate_hz = r->positive();
  g.h = geometry_from(c.at("geometry"));
  const Cursor s = c.at("sensors");
  if (s.is_map()) {
    s.allow_only({"model"});
    g.sensors.assign(static_cast<std::size_t>(g.h.rows()), model_ref(s.at("model")));
  } else if (s.is_seq()) {
    for (const auto& item : s.items()) {
      item.allow_only({"model"});
      g.sensors.push_back(model_ref(item.at("model")));
    }
    if (static_cast<long>(g.sensors.size()) != g.h.rows())
      s.fail("lists " + std::to_string(g.sensors.size()) + " sensors but the geometry has " +
             std::to_string(g.h.rows()) + " axes");
  } else {
    s.fail("expected {model: ...} for every channel, or a list with one {model: ...} per channel");
  }
  if (auto f = c.opt("filters")) g.filters = filters_from(*f);
  if (auto d = c.opt("detection")) {
    d->allow_only({"tau_deg_s"});
    if (auto t = d->opt("tau_deg_s")) g.tau_deg_s = t->positive();
  }
  if (g.h.rows() < 4) c.at("geometry").fail("detection needs at least 4 channels");
  if (auto hc = c.opt("helper")) {
    hc->allow_only({"count", "axis", "model"});
    g.helper_count = static_cast<int>(hc->at("count").integer(1, 63));
    const Cursor ax = hc->at("axis");
    if (ax.is_map()) {
      ax.allow_only({"azimuth_deg", "elevation_deg"});
      g.helper_axis = axis_from_az_el_deg(ax.at("azimuth_deg").number(), ax.at("elevation_deg").number());
    } else {
      const auto v = ax.items();
      if (v.size() != 3) ax.fail("expected [x, y, z] or {azimuth_deg, elevation_deg}");
      for (int i = 0; i < 3; ++i) g.helper_axis(i) = v[static_cast<std::size_t>(i)].number();
      const double norm = g.helper_axis.norm();
      if (std::abs(norm - 1.0) > 1e-6) ax.fail("the axis must be a unit vector (norm " + std::to_string(norm) + ")");
    }
    g.helper_spec = model_ref(hc->at("model"));
    const auto problems = geometry_problems(g.h_with_helper());
    if (!problems.empty()) ax.fail("with the helper as sensor " + std::to_string(g.h.rows() + 1) + ": " + problems.front().message);
  }
  if (auto iso = c.opt("isolation")) {
    iso->require_map();
    g.isolation.plugin = iso->at("plugin").text();
    g.isolation.source = iso->source().file + ":" + std::to_string(iso->line());
    flatten_params(iso->node(), "", iso->source().file, iso->line(), g.isolation);
  }
  return g;
}

GroupModel group_from_file(const std::string& path) {
  const std::string text = read_file(path);
  Source src{path, dir_of(path)};
  const YAML::Node root = load_text(text, path);
  return group_from(top(root, src, "group"));
}

const std::set<std::string>& fault_keys_for(FaultType t) {
  static const std::set<std::string> step{"magnitude_deg_s"}, ramp{"slope_deg_s2"}, none{},
      cyclic{"amplitude_deg_s", "frequency_hz"}, erratic{"sigma_deg_s", "correlation_time_s"},
      spike{"magnitude_deg_s", "spike_count", "spike_interval_s"},
      stuck_var{"sigma_deg_s", "sigma_growth_deg_s2"}, sat{"limit_deg_s", "gain_beyond"};
  switch (t) {
    case FaultType::step: return step;
    case FaultType::ramp: return ramp;
    case FaultType::stuck: return none;
    case FaultType::cyclic: return cyclic;
    case FaultType::erratic: return erratic;
    case FaultType::spike: return spike;
    case FaultType::stuck_variance: return stuck_var;
    case FaultType::saturation: return sat;
  }
  return none;
}

}  // namespace

bool set_fault_parameter(FaultSpec& f, const std::string& key, double v) {
  if (key == "magnitude_deg_s") f.magnitude_deg_s = v;
  else if (key == "slope_deg_s2") f.slope_deg_s2 = v;
  else if (key == "amplitude_deg_s") f.amplitude_deg_s = v;
  else if (key == "frequency_hz") f.frequency_hz = v;
  else if (key == "sigma_deg_s") f.sigma_deg_s = v;
  else if (key == "correlation_time_s") f.correlation_time_s = v;
  else if (key == "sigma_growth_deg_s2") f.sigma_growth_deg_s2 = v;
  else if (key == "spike_count") f.spike_count = static_cast<int>(std::lround(v));
  else if (key == "spike_interval_s") f.spike_interval_s = v;
  else if (key == "limit_deg_s") f.limit_deg_s = v;
  else if (key == "gain_beyond") f.gain_beyond = v;
  else if (key == "onset_s") f.onset_s = v;
  else if (key == "duration_s") f.duration_s = v;
  else return false;
  return true;
}

namespace {

Trajectory trajectory_from(const Cursor& t) {
  Trajectory tr;
  if (t.is_map()) {
    t.allow_only({"constant_deg_s", "constant_m_s2"});
    if (t.has("constant_deg_s") == t.has("constant_m_s2")) t.fail("give one of constant_deg_s or constant_m_s2");
    const std::string key = t.has("constant_deg_s") ? "constant_deg_s" : "constant_m_s2";
    const auto v = t.at(key).items();
    if (v.size() != 3) t.at(key).fail("expected [x, y, z]");
    tr.kind = Trajectory::Kind::constant;
    for (int i = 0; i < 3; ++i) tr.constant_deg_s(i) = v[static_cast<std::size_t>(i)].number();
  } else {
    const std::string k = t.text();
    if (k == "zero") tr.kind = Trajectory::Kind::zero;
    else if (k == "thesis_eq_4_1") tr.kind = Trajectory::Kind::thesis_eq_4_1;
    else t.fail("unknown trajectory '" + k + "' (expected zero, thesis_eq_4_1 or {constant_deg_s: [x, y, z]})");
  }
  return tr;
}

/// `group:` / `config:` is a path to a group file or an inline group mapping.
GroupModel group_ref(const Cursor& gref) { return file_or_inline(gref, "group", group_from, group_from_file); }

/// One fault entry {type, channel (1-based), onset_s, duration_s, the mode's parameters}, for
/// experiments and scenarios alike. Parameters may be written with the accelerometer units
/// (*_m_s2 for *_deg_s, *_m_s3 for *_deg_s2). With `sweep_key`, one parameter may be a list:
/// its name and values go there and the spec holds the first.
FaultSpec fault_entry_from(const Cursor& f, int channels, double run_duration_s, const char* run_kind,
                           std::string* sweep_key = nullptr, std::vector<double>* sweep_values = nullptr) {
  f.require_map();
  const Cursor type_c = f.at("type");
  const auto type = fault_type_from_string(type_c.text());
  if (!type) type_c.fail("unknown fault type '" + type_c.text() +
                         "' (expected step, ramp, stuck, cyclic, erratic, spike, stuck_variance, saturation)");
  auto accel_alias = [](const std::string& k) {
    auto ends = [&](const char* suf) {
      const std::size_t n = std::strlen(suf);
      return k.size() > n && k.compare(k.size() - n, n, suf) == 0;
    };
    if (ends("_deg_s2")) return k.substr(0, k.size() - 7) + "_m_s3";
    if (ends("_deg_s")) return k.substr(0, k.size() - 6) + "_m_s2";
    return std::string();
  };
  std::set<std::string> allowed{"type", "channel", "onset_s", "duration_s"};
  for (const auto& k : fault_keys_for(*type)) {
    allowed.insert(k);
    if (const std::string a = accel_alias(k); !a.empty()) allowed.insert(a);
  }
  f.allow_only(allowed);
  FaultSpec spec;
  spec.type = *type;
  spec.channel = static_cast<int>(f.at("channel").integer(1, channels)) - 1;
  spec.onset_s = f.at("onset_s").non_negative();
  if (spec.onset_s >= run_duration_s)
    f.at("onset_s").fail(std::string("the onset must come before the end of the ") + run_kind + " (duration_s)");
  if (auto d = f.opt("duration_s")) spec.duration_s = d->non_negative();
  for (const auto& key : fault_keys_for(*type)) {
    auto v = f.opt(key);
    if (const std::string a = accel_alias(key); !a.empty() && f.has(a)) {
      if (v) f.at(a).fail("give either " + key + " or " + a + ", not both");
      v = f.opt(a);
    }
    if (!v) continue;
    if (v->is_seq() && sweep_key) {
      if (!sweep_key->empty()) v->fail("only one fault parameter may be a list (already sweeping " + *sweep_key + ")");
      *sweep_key = key;
      *sweep_values = v->numbers();
      set_fault_parameter(spec, key, sweep_values->front());
    } else {
      set_fault_parameter(spec, key, v->number());
    }
  }
  try {
    validate_fault_spec(spec);
    if (sweep_key)
      for (double sv : *sweep_values) {
        FaultSpec probe = spec;
        set_fault_parameter(probe, *sweep_key, sv);
        validate_fault_spec(probe);
      }
  } catch (const ModelError& err) {
    f.fail(err.what());
  }
  return spec;
}

ExperimentConfig experiment_from(const Cursor& c) {
  c.allow_only({"name", "group", "protocol", "runs", "seed", "duration_s", "trajectory", "tau_deg_s", "fault"});
  ExperimentConfig e;
  e.name = c.at("name").text();
  const Cursor gref = c.at("group");
  e.group = group_ref(gref);
  const Cursor proto = c.at("protocol");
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

Quantity quantity_from(const Cursor& q) {
  const std::string v = q.text();
  if (v == "angular_rate") return Quantity::angular_rate;
  if (v == "specific_force") return Quantity::specific_force;
  q.fail("unknown quantity '" + v + "' (expected angular_rate or specific_force)");
}

/// The group's sensor files must be written in the unit of the quantity.
void check_units(const GroupModel& g, Quantity q, const Cursor& where) {
  const std::string want = q == Quantity::angular_rate ? "deg_s" : "m_s2";
  auto bad = [&](const SensorSpec& s) { return s.unit != want; };
  bool mismatch = false;
  for (const auto& s : g.sensors) mismatch = mismatch || bad(s);
  if (g.helper_count > 0) mismatch = mismatch || bad(g.helper_spec);
  if (mismatch)
    where.fail(std::string("the group's sensor models are not in ") + unit_of(q) + " (quantity " + to_string(q) +
               "): a gyro model uses *_deg_h/*_deg_s keys, an accelerometer model *_m_s2 keys");
}

std::string group_id_from(const Cursor& c) {
  const std::string id = c.text();
  if (id.empty() || id.size() > 31) c.fail("a group id has 1 to 31 characters");
  for (char ch : id)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
      c.fail("a group id uses letters, digits, '_' and '-' only");
  return id;
}

/// The part of a service or scenario group entry both share: a unique wire id, the quantity,
/// the group model in that quantity's unit. Returns the `config` cursor.
template <class WireGroup>
Cursor wire_group_from(const Cursor& item, std::set<std::string>& ids, WireGroup& g) {
  const Cursor idc = item.at("id");
  g.id = group_id_from(idc);
  if (!ids.insert(g.id).second) idc.fail("duplicate group id '" + g.id + "'");
  if (auto q = item.opt("quantity")) g.quantity = quantity_from(*q);
  const Cursor cfg = item.at("config");
  g.group = group_ref(cfg);
  check_units(g.group, g.quantity, cfg);
  if (g.group.h.rows() + g.group.helper_count > 64) cfg.fail("a group has at most 64 channels on the wire");
  return cfg;
}

ServiceConfig service_from(const Cursor& c) {
  c.allow_only({"name", "domain_id", "log_level", "heartbeat_ms", "deadline_ms", "liveliness_lease_ms",
                "alignment", "groups"});
  ServiceConfig s;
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
  const Cursor groups = c.at("groups");
  std::set<std::string> ids;
  for (const auto& item : groups.items()) {
    item.allow_only({"id", "quantity", "config"});
    ServiceGroup g;
    wire_group_from(item, ids, g);
    g.source = item.source().file + ":" + std::to_string(item.line());
    s.groups.push_back(std::move(g));
  }
  if (s.groups.empty()) groups.fail("the service needs at least one group");
  return s;
}

BadSampleSpec::Kind bad_kind_from(const Cursor& k) {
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

ScenarioConfig scenario_from(const Cursor& c) {
  c.allow_only({"name", "duration_s", "real_time", "rate_hz", "start_delay_s", "seed", "trajectory", "groups"});
  ScenarioConfig s;
  s.name = c.at("name").text();
  s.duration_s = c.at("duration_s").positive();
  if (auto r = c.opt("real_time")) {
    const std::string v = r->text();
    if (v == "true" || v == "yes") s.real_time = true;
    else if (v == "false" || v == "no") s.real_time = false;
    else r->fail("expected true or false");
  }
  if (auto r = c.opt("rate_hz")) s.rate_hz = r->positive();
  if (auto d = c.opt("start_delay_s")) s.start_delay_s = d->non_negative();
  if (auto sd = c.opt("seed")) s.seed = static_cast<std::uint64_t>(sd->integer(0, std::numeric_limits<long>::max()));
  if (auto t = c.opt("trajectory")) s.trajectory = trajectory_from(*t);
  const Cursor groups = c.at("groups");
  std::set<std::string> ids;
  for (const auto& item : groups.items()) {
    item.allow_only({"id", "quantity", "config", "trajectory", "faults", "bad_samples", "replay"});
    ScenarioGroup g;
    g.trajectory = s.trajectory;
    if (auto t = item.opt("trajectory")) g.trajectory = trajectory_from(*t);
    const Cursor cfg = wire_group_from(item, ids, g);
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
      const Cursor fc = r->at("file");
      rs.file = resolve(c.source(), fc.text());
      std::error_code ec;
      if (!fs::exists(rs.file, ec)) fc.fail("replay log '" + fc.text() + "' not found (looked for " + rs.file + ")");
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

}  // namespace

const char* to_string(Quantity q) { return q == Quantity::angular_rate ? "angular_rate" : "specific_force"; }
const char* unit_of(Quantity q) { return q == Quantity::angular_rate ? "deg/s" : "m/s^2"; }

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

ServiceConfig parse_service(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  Source src{file, base_dir};
  return service_from(top(load_text(yaml, file), src, "service"));
}
ServiceConfig load_service(const std::string& path) { return parse_service(read_file(path), path, dir_of(path)); }
ScenarioConfig parse_scenario(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  Source src{file, base_dir};
  return scenario_from(top(load_text(yaml, file), src, "scenario"));
}
ScenarioConfig load_scenario(const std::string& path) { return parse_scenario(read_file(path), path, dir_of(path)); }

SensorSpec parse_sensor_model(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  Source src{file, base_dir};
  return sensor_from(top(load_text(yaml, file), src, "sensor_model"));
}
GroupModel parse_group(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  Source src{file, base_dir};
  return group_from(top(load_text(yaml, file), src, "group"));
}
ExperimentConfig parse_experiment(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  Source src{file, base_dir};
  return experiment_from(top(load_text(yaml, file), src, "experiment"));
}

SensorSpec load_sensor_model(const std::string& path) { return sensor_model_from_file(path); }
GroupModel load_group(const std::string& path) { return group_from_file(path); }
ExperimentConfig load_experiment(const std::string& path) {
  return parse_experiment(read_file(path), path, dir_of(path));
}

FileKind validate_file(const std::string& path) {
  const std::string text = read_file(path);
  const YAML::Node root = load_text(text, path);
  Source src{path, dir_of(path)};
  const Cursor c = top(root, src, "");
  const std::string kind = root.begin()->first.Scalar();
  if (kind == "sensor_model") {
    sensor_from(c);
    return FileKind::sensor_model;
  }
  // Loads the plugin a group names and runs its initialize; failures point at `where`, or,
  // when the plugin names one of its own settings ("key 'eps_deg_s': ...") and `iso` (the
  // isolation subtree of this file) has it, at that setting.
  auto check_plugin = [&](const GroupModel& g, const Cursor& where, const std::optional<Cursor>& iso = std::nullopt) {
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
  throw ConfigError(path, root.begin()->first.Mark().line + 1, kind,
                    "unknown top-level key (expected sensor_model, group, experiment, service or scenario)");
}

}  // namespace fdi::config
