#include "fdi/config/group_config.hpp"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fdi/model/geometry.hpp"
#include "fdi/model/units.hpp"

namespace fdi::config {

namespace {

/// A sigma given with one unit suffix: `<base>_deg_h` or `<base>_deg_s` (gyros) or
/// `<base>_m_s2` (accelerometers), exactly one.
double sigma_deg_s(const Node& c, const std::string& base, bool required) {
  const bool h = c.has(base + "_deg_h");
  const bool s = c.has(base + "_deg_s");
  const bool a = c.has(base + "_m_s2");
  if (int(h) + int(s) + int(a) > 1)
    c.at(base + (a ? "_m_s2" : "_deg_s")).fail("give one of " + base + "_deg_h, " + base + "_deg_s or " + base + "_m_s2");
  if (h) return units::deg_h_to_deg_s(c.at(base + "_deg_h").non_negative());
  if (s) return c.at(base + "_deg_s").non_negative();
  if (a) return c.at(base + "_m_s2").non_negative();
  if (required)
    c.fail_key(base + "_deg_h", "missing required key (or " + base + "_deg_s, or " + base + "_m_s2 for an accelerometer)");
  return 0.0;
}

/// `geometry:`. With units beside it (`with_units`), only explicit rows, judged later with the
/// units by their parity signatures; alone, the thesis's rule (no coplanar triad).
MatrixX3 geometry_from(const Node& c, bool with_units = false) {
  c.allow_only({"preset", "n", "rows"});
  if (with_units && !c.has("rows")) c.fail("with units, the single-axis sensors are given as explicit 'rows'");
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
      for (int j = 0; j < 3; ++j) h(static_cast<long>(i), j) = v[static_cast<std::size_t>(j)].number();
      if (with_units && std::abs(h.row(static_cast<long>(i)).norm() - 1.0) > 1e-6) rows[i].fail("the axis must be a unit vector");
    }
    if (c.has("n")) c.at("n").fail("'n' goes with a cone preset, not with explicit rows");
    if (with_units) return h;
  } else {
    const Node p = c.at("preset");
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

FilterSpec filters_from(const Node& c) {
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

}  // namespace

SensorSpec sensor_model_from(const Node& c) {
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

SensorSpec sensor_model_ref(const Node& c) {
  if (auto path = c.file_reference("sensor model")) return load_sensor_model(*path);
  return sensor_model_from(c);
}

namespace {
Eigen::Matrix3d rotation_from(const Node& u);
void units_from(const Node& list, GroupModel& g);
void sensors_from(const Node& s, GroupModel& g);
void helper_from(const Node& hc, GroupModel& g);
}  // namespace

GroupModel group_from(const Node& c) {
  c.allow_only({"name", "sample_rate_hz", "geometry", "sensors", "units", "filters", "detection", "helper", "isolation"});
  GroupModel g;
  g.name = c.at("name").text();
  if (auto r = c.opt("sample_rate_hz")) g.sample_rate_hz = r->positive();
  const auto units = c.opt("units");
  if (!units || c.has("geometry")) {
    // with units the single-axis sensors are judged with them (isolability_problems below)
    g.h = geometry_from(c.at("geometry"), units.has_value());
    sensors_from(c.at("sensors"), g);
  } else if (c.has("sensors")) {
    c.at("sensors").fail("'sensors' gives the specs of the geometry's single-axis sensors: add 'geometry', or give each unit its 'model'");
  }
  if (units) units_from(*units, g);
  if (auto f = c.opt("filters")) g.filters = filters_from(*f);
  if (auto d = c.opt("detection")) {
    d->allow_only({"tau_deg_s"});
    if (auto t = d->opt("tau_deg_s")) g.tau_deg_s = t->positive();
  }
  if (g.h.rows() < 4) (units ? *units : c.at("geometry")).fail("detection needs at least 4 channels");
  if (units) {
    std::vector<std::string> names;
    for (int i = 0; i < g.h.rows(); ++i) names.push_back(channel_name(g, i));
    const auto problems = isolability_problems(g.h, names);
    if (!problems.empty()) units->fail(problems.front().message);
  }
  if (auto hc = c.opt("helper")) {
    if (units) hc->fail("a helper (aux sensor or cluster) goes with single-axis groups; list a low-grade unit under 'units' instead");
    helper_from(*hc, g);
  }
  if (auto iso = c.opt("isolation")) {
    iso->require_map();
    g.isolation.plugin = iso->at("plugin").text();
    g.isolation.source = iso->source().file + ":" + std::to_string(iso->line());
    // the plugin validates its own settings; it gets them flattened, each with its file:line
    for (auto& setting : iso->flatten({"plugin"})) {
      g.isolation.params.emplace_back(std::move(setting.key), std::move(setting.value));
      g.isolation.param_sources.push_back(std::move(setting.source));
    }
  }
  return g;
}

namespace {

/// rotation_deg: [roll, pitch, yaw] of the unit's frame in the body frame (z-y-x Euler
/// angles: body_from_unit = Rz(yaw) Ry(pitch) Rx(roll)); or matrix: 3 rows (body_from_unit).
Eigen::Matrix3d rotation_from(const Node& u) {
  const bool euler = u.has("rotation_deg");
  const bool matrix = u.has("body_from_unit");
  if (euler && matrix) u.at("body_from_unit").fail("give one of rotation_deg or body_from_unit");
  if (matrix) {
    const Node m = u.at("body_from_unit");
    const auto rows = m.items();
    if (rows.size() != 3) m.fail("expected 3 rows of 3 numbers");
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) {
      const auto v = rows[static_cast<std::size_t>(i)].items();
      if (v.size() != 3) rows[static_cast<std::size_t>(i)].fail("each row holds 3 numbers");
      for (int j = 0; j < 3; ++j) r(i, j) = v[static_cast<std::size_t>(j)].number();
    }
    if (!(r.transpose() * r).isIdentity(1e-6) || r.determinant() < 0)
      m.fail("not a rotation matrix (orthonormal, determinant +1)");
    return r;
  }
  if (!euler) return Eigen::Matrix3d::Identity();
  const Node e = u.at("rotation_deg");
  const auto v = e.items();
  if (v.size() != 3) e.fail("expected [roll, pitch, yaw] in degrees");
  const double d2r = 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(v[2].number() * d2r, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(v[1].number() * d2r, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(v[0].number() * d2r, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return r;
}

void units_from(const Node& list, GroupModel& g) {
  if (!list.is_seq()) list.fail("expected a list of units, each {name, model, rotation_deg}");
  std::set<std::string> names;
  if (g.channel_unit.empty()) {
    g.channel_unit.assign(static_cast<std::size_t>(g.h.rows()), -1);
    g.channel_axis.assign(static_cast<std::size_t>(g.h.rows()), -1);
  }
  for (const auto& item : list.items()) {
    item.allow_only({"name", "model", "models", "rotation_deg", "body_from_unit"});
    UnitSpec u;
    u.name = item.at("name").text();
    if (!names.insert(u.name).second) item.at("name").fail("duplicate unit name '" + u.name + "'");
    const bool one = item.has("model");
    if (one == item.has("models")) item.fail("give 'model' (the same spec for the 3 axes) or 'models' (one per axis x, y, z)");
    if (one) {
      u.axes.fill(sensor_model_ref(item.at("model")));
    } else {
      const Node ms = item.at("models");
      const auto v = ms.items();
      if (v.size() != 3) ms.fail("expected 3 models, for the x, y and z axes");
      for (std::size_t a = 0; a < 3; ++a) u.axes[a] = sensor_model_ref(v[a]);
    }
    u.body_from_unit = rotation_from(item);
    g.add_unit(std::move(u));
  }
  if (g.units.empty()) list.fail("lists no unit");
}

void sensors_from(const Node& s, GroupModel& g) {
  if (s.is_map()) {
    s.allow_only({"model"});
    g.sensors.assign(static_cast<std::size_t>(g.h.rows()), sensor_model_ref(s.at("model")));
  } else if (s.is_seq()) {
    for (const auto& item : s.items()) {
      item.allow_only({"model"});
      g.sensors.push_back(sensor_model_ref(item.at("model")));
    }
    if (static_cast<long>(g.sensors.size()) != g.h.rows())
      s.fail("lists " + std::to_string(g.sensors.size()) + " sensors but the geometry has " +
             std::to_string(g.h.rows()) + " axes");
  } else {
    s.fail("expected {model: ...} for every channel, or a list with one {model: ...} per channel");
  }
}

void helper_from(const Node& hc, GroupModel& g) {
  hc.allow_only({"count", "axis", "model"});
  g.helper_count = static_cast<int>(hc.at("count").integer(1, 63));
  const Node ax = hc.at("axis");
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
  g.helper_spec = sensor_model_ref(hc.at("model"));
  const auto problems = geometry_problems(g.h_with_helper());
  if (!problems.empty()) ax.fail("with the helper as sensor " + std::to_string(g.h.rows() + 1) + ": " + problems.front().message);
}

}  // namespace

GroupModel group_ref(const Node& c) {
  if (auto path = c.file_reference("group")) return load_group(*path);
  return group_from(c);
}

SensorSpec load_sensor_model(const std::string& path) { return sensor_model_from(Document::load(path).top("sensor_model")); }
GroupModel load_group(const std::string& path) { return group_from(Document::load(path).top("group")); }

SensorSpec parse_sensor_model(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  return sensor_model_from(Document::parse(yaml, file, base_dir).top("sensor_model"));
}
GroupModel parse_group(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  return group_from(Document::parse(yaml, file, base_dir).top("group"));
}

}  // namespace fdi::config
