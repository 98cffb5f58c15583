#include "experiment_config.hpp"

#include <cstdlib>
#include <limits>

#include "fdi/sim_config/trajectory_config.hpp"
#include "fdi/model/error.hpp"

namespace fdi::config {

namespace {

/// "file:line" (as RecordingRef::source holds it) as a ConfigError's place.
[[noreturn]] void fail_at(const std::string& source, const std::string& key, const std::string& message) {
  const auto colon = source.rfind(':');
  int line = 0;
  if (colon != std::string::npos) line = std::atoi(source.c_str() + colon + 1);
  throw ConfigError(colon != std::string::npos ? source.substr(0, colon) : source, line, key, message);
}

Protocol protocol_from(const Node& proto) {
  const std::string p = proto.text();
  if (p == "false_alarm") return Protocol::false_alarm;
  if (p == "detection") return Protocol::detection;
  if (p == "isolation") return Protocol::isolation;
  proto.fail("unknown protocol '" + p + "' (expected false_alarm, detection or isolation)");
}

/// `recordings:` beside the group: the replay needs a group of units and recordings with as many.
void real_data_from(const Node& c, ExperimentConfig& e) {
  for (const char* k : {"duration_s", "trajectory", "runs", "tau_deg_s"})
    if (c.has(k))
      c.at(k).fail("not used by a real-data experiment (recordings:): the recordings give the data and their "
                   "length; the group gives the detection settings");
  c.allow_only({"name", "group", "protocol", "seed", "recordings", "recording_format", "runs_per_recording", "fault",
                "retime"});
  if (auto r = c.opt("retime")) e.retime = retime_from(*r);
  const Node gref = c.at("group");
  if (e.group.units.empty() || e.group.single_axis_count() > 0 || e.group.helper_count > 0)
    gref.fail("a real-data experiment replays recordings of 3-axis units: its group must list only 'units' (no "
              "single-axis sensors, no helper)");
  if (e.protocol == Protocol::detection)
    c.at("protocol").fail("a real-data experiment runs protocol false_alarm or isolation");
  std::optional<recording::RecordingFormat> format;
  if (auto f = c.opt("recording_format")) format = recording::recording_format_ref(*f);
  e.recordings = recording::recordings_from(c.at("recordings"), format);
  for (const auto& r : e.recordings)
    if (r.format.units.size() != e.group.units.size())
      fail_at(r.source, c.at("recordings").key(),
              "recording '" + r.path + "' has " + std::to_string(r.format.units.size()) + " unit(s) (format '" +
                  r.format.name + "'), group '" + e.group.name + "' " + std::to_string(e.group.units.size()) +
                  ": the recording's unit u feeds the group's unit u");
    else if (quantity_of(e.group) == Quantity::specific_force && !r.format.has_specific_force())
      fail_at(r.source, c.at("recordings").key(),
              "recording '" + r.path + "': group '" + e.group.name + "' measures specific force (m/s^2), but format '" +
                  r.format.name + "' (" + r.format.source +
                  ") gives no specific_force_columns for every unit (its accelerometer columns)");
  const auto fault = c.opt("fault");
  if (e.protocol == Protocol::false_alarm) {
    if (fault) fault->fail("a false_alarm experiment has no fault");
    if (auto r = c.opt("runs_per_recording"))
      r->fail("a false_alarm experiment replays each recording once, as it is");
    return;
  }
  if (auto r = c.opt("runs_per_recording")) e.runs_per_recording = r->integer(1, 1000000);
  const Node f = c.at("fault");
  e.recording_fault = recording_fault_from(f, e.group, &e.sweep_parameter, &e.sweep_values);
  e.fault_source = f.source().file + ":" + std::to_string(f.line());
}

}  // namespace

RetimeSpec retime_from(const Node& r) {
  r.require_map();
  r.allow_only({"rate_hz", "rates_hz", "drift_ppm", "jitter_ms", "burst_samples", "delivery_ms", "drop_probability",
                "late_probability", "late_ms", "bad_sample_probability", "max_gap_ms", "future_tolerance_ms"});
  RetimeSpec s;
  if (r.has("rate_hz") && r.has("rates_hz"))
    r.at("rates_hz").fail("give either rate_hz: [min, max] (a range) or rates_hz: [...] (a set), not both");
  if (auto v = r.opt("rate_hz")) {
    const std::vector<double> mm = v->is_seq() ? v->numbers() : std::vector<double>{};
    if (mm.size() != 2 || !(mm[0] > 0.0) || !(mm[1] >= mm[0]))
      v->fail("expected [min_hz, max_hz] with 0 < min <= max: each unit's rate is drawn log-uniformly in it");
    s.rate_min_hz = mm[0];
    s.rate_max_hz = mm[1];
  }
  if (auto v = r.opt("rates_hz")) {
    s.rates_hz = v->numbers();
    for (double x : s.rates_hz)
      if (!(x > 0.0)) v->fail("every rate must be > 0 Hz");
  }
  if (auto v = r.opt("drift_ppm")) s.drift_ppm = v->non_negative();
  if (auto v = r.opt("jitter_ms")) s.jitter_ms = v->non_negative();
  if (auto v = r.opt("burst_samples")) {
    if (v->is_seq()) {
      const std::vector<Node> mm = v->items();
      if (mm.size() != 2) v->fail("expected N or [min, max]: each unit's FIFO burst size is drawn uniformly in it");
      s.burst_min = static_cast<int>(mm[0].integer(1, 100000));
      s.burst_max = static_cast<int>(mm[1].integer(s.burst_min, 100000));
    } else {
      s.burst_min = s.burst_max = static_cast<int>(v->integer(1, 100000));
    }
  }
  if (auto v = r.opt("delivery_ms")) s.delivery_ms = v->non_negative();
  auto probability = [](const Node& v) {
    const double p = v.number();
    if (!(p >= 0.0 && p <= 1.0)) v.fail("a probability is in [0, 1]");
    return p;
  };
  if (auto v = r.opt("drop_probability")) s.drop_probability = probability(*v);
  if (auto v = r.opt("late_probability")) s.late_probability = probability(*v);
  if (auto v = r.opt("late_ms")) s.late_ms = v->non_negative();
  if (auto v = r.opt("bad_sample_probability")) s.bad_sample_probability = probability(*v);
  if (auto v = r.opt("max_gap_ms")) s.max_gap_ms = v->positive();
  if (auto v = r.opt("future_tolerance_ms")) s.future_tolerance_ms = v->non_negative();
  try {
    validate_retime_spec(s);
  } catch (const ModelError& err) {
    r.fail(err.what());
  }
  return s;
}

RecordingFaultPlan recording_fault_from(const Node& f, const GroupModel& g, std::string* sweep_key,
                                        std::vector<double>* sweep_values) {
  f.require_map();
  RecordingFaultPlan plan;
  const Node type_c = f.at("type");
  const std::string tname = type_c.text();
  plan.dropout = tname == "dropout";
  if (!plan.dropout) {
    const auto type = fault_type_from_string(tname);
    if (!type)
      type_c.fail("unknown fault type '" + tname +
                  "' (expected step, ramp, stuck, cyclic, erratic, spike, stuck_variance, saturation or dropout)");
    plan.spec.type = *type;
  }
  std::set<std::string> allowed{"type", "target", "unit", "axis", "onset_window_s", "duration_s"};
  std::vector<std::string> params{"duration_s"};
  // the parameters in the group's unit: magnitude_m_s2 for accelerometers, magnitude_deg_s for gyros
  const bool accel = quantity_of(g) == Quantity::specific_force;
  if (!plan.dropout)
    for (const auto& gyro : fault_parameter_keys(plan.spec.type)) {
      const std::string other = accel_key(gyro);
      const std::string k = accel && !other.empty() ? other : gyro;
      if (!other.empty() && f.has(k == gyro ? other : gyro))
        f.at(k == gyro ? other : gyro)
            .fail(std::string("group '") + g.name + "' measures " + (accel ? "specific force (m/s^2)" : "angular rate (deg/s)") +
                  ": give " + k);
      allowed.insert(k);
      params.push_back(k);
    }
  f.allow_only(allowed);

  const Node target = f.at("target");
  if (target.text() == "axis") plan.target = FaultTarget::axis;
  else if (target.text() == "unit") plan.target = FaultTarget::unit;
  else target.fail("unknown target '" + target.text() + "' (expected axis or unit)");
  const int units = static_cast<int>(g.units.size());
  if (auto u = f.opt("unit")) {
    if (!(u->is_scalar() && u->text() == "random")) plan.unit = static_cast<int>(u->integer(1, units)) - 1;
  }
  if (auto a = f.opt("axis")) {
    if (plan.target == FaultTarget::unit) a->fail("a unit fault hits the unit's three axes: give no axis");
    const std::string t = a->text();
    if (t == "x") plan.axis = 0;
    else if (t == "y") plan.axis = 1;
    else if (t == "z") plan.axis = 2;
    else if (t != "random") a->fail("unknown axis '" + t + "' (expected random, x, y or z)");
  }

  const Node win = f.at("onset_window_s");
  const std::vector<Node> w = win.is_seq() ? win.items() : std::vector<Node>{};
  if (w.size() != 2)
    win.fail("expected [start_s, end_margin_s]: the onset is uniform between start_s after the recording's start and "
             "end_margin_s before its end");
  plan.onset_start_s = w[0].non_negative();
  plan.onset_end_margin_s = w[1].non_negative();
  if (const std::string* cal = g.isolation.find("calibration_s")) {
    char* end = nullptr;
    const double cal_s = std::strtod(cal->c_str(), &end);
    if (end == cal->c_str() || *end != '\0')
      win.fail("the group's calibration_s ('" + *cal + "', " + g.isolation.source_of("calibration_s") + ") is not a number");
    if (plan.onset_start_s < cal_s)
      w[0].fail("the onset window starts at " + w[0].text() + " s, before the strategy's calibration ends (calibration_s: " +
                *cal + " at " + g.isolation.source_of("calibration_s") +
                "): a fault injected while it calibrates would be learnt as the unit's normal behaviour");
  }

  for (const auto& key : params) {
    auto v = f.opt(key);
    if (!v) continue;
    if (v->is_seq() && sweep_key) {
      if (!sweep_key->empty()) v->fail("only one fault parameter may be a list (already sweeping " + *sweep_key + ")");
      *sweep_key = key;
      *sweep_values = v->numbers();
      set_fault_parameter(plan.spec, key, sweep_values->front());
    } else {
      set_fault_parameter(plan.spec, key, v->number());
    }
  }
  try {
    validate_fault_spec(plan.spec);
    if (sweep_key)
      for (double sv : *sweep_values) {
        FaultSpec probe = plan.spec;
        set_fault_parameter(probe, *sweep_key, sv);
        validate_fault_spec(probe);
      }
  } catch (const ModelError& err) {
    f.fail(err.what());
  }
  return plan;
}

ExperimentConfig experiment_from(const Node& c) {
  c.require_map();
  const bool real = c.has("recordings");
  if (!real)
    c.allow_only({"name", "group", "protocol", "runs", "seed", "duration_s", "trajectory", "tau_deg_s", "fault"});
  ExperimentConfig e;
  e.name = c.at("name").text();
  const Node gref = c.at("group");
  e.group = group_ref(gref);
  e.protocol = protocol_from(c.at("protocol"));
  if (e.protocol == Protocol::isolation && e.group.isolation.plugin.empty())
    gref.fail("an isolation experiment needs a group with an 'isolation: {plugin: ...}' section");
  if (auto s = c.opt("seed")) e.seed = static_cast<std::uint64_t>(s->integer(0, std::numeric_limits<long>::max()));
  if (real) {
    real_data_from(c, e);
    return e;
  }
  if (auto r = c.opt("runs")) e.runs = r->integer(1, 10000000);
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
