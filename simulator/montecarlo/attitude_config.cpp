#include "attitude_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "experiment_config.hpp"
#include "fdi/config/group_config.hpp"

namespace fdi::config {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// Numbers of a list key: each > 0, strictly ascending.
std::vector<double> ascending_positive(const Node& n, const std::string& what) {
  std::vector<double> v = n.numbers();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0.0)) n.fail("every " + what + " must be > 0");
    if (i > 0 && !(v[i] > v[i - 1])) n.fail("the " + what + "s must be listed in ascending order, each once");
  }
  return v;
}

}  // namespace

AttitudeStudy attitude_study_from(const Node& c) {
  c.require_map();
  c.allow_only({"name", "group", "recording_format", "recordings", "seed", "runs_per_recording", "fault", "horizon_s",
                "report_times_s", "isolation_delays_s", "plot_magnitude_deg_s"});
  AttitudeStudy s;
  s.file = c.source().file;
  s.name = c.at("name").text();
  const Node gref = c.at("group");
  s.group = group_ref(gref);
  if (s.group.units.empty() || s.group.single_axis_count() > 0 || s.group.helper_count > 0)
    gref.fail("the study replays recordings of 3-axis units: its group must list only 'units' (no single-axis "
              "sensors, no helper)");
  if (s.group.isolation.plugin.empty())
    gref.fail("the study compares the service's recovered rate: the group needs an 'isolation: {plugin: ...}' section");
  if (auto v = c.opt("seed")) s.seed = static_cast<std::uint64_t>(v->integer(0, std::numeric_limits<long>::max()));
  if (auto v = c.opt("runs_per_recording")) s.runs_per_recording = v->integer(1, 100000);

  if (auto f = c.opt("recording_format")) s.format = recording::recording_format_ref(*f);
  const Node list = c.at("recordings");
  s.recordings = recording::recordings_from(list, s.format);
  for (const auto& r : s.recordings)
    if (r.format.units.size() != s.group.units.size())
      list.fail("recording '" + r.path + "' has " + std::to_string(r.format.units.size()) + " unit(s) (format '" +
                r.format.name + "'), group '" + s.group.name + "' " + std::to_string(s.group.units.size()) +
                ": the recording's unit u feeds the group's unit u");

  if (auto h = c.opt("horizon_s")) s.horizon_s = h->positive();
  const Node f = c.at("fault");
  std::string sweep_key;
  std::vector<double> sweep;
  s.fault = recording_fault_from(f, s.group, &sweep_key, &sweep);
  s.fault_source = f.source().file + ":" + std::to_string(f.line());
  if (s.fault.dropout || s.fault.spec.type != FaultType::step)
    f.at("type").fail("the attitude study injects a step (its cost grows as magnitude x time)");
  if (s.fault.target != FaultTarget::axis) f.at("target").fail("the attitude study faults one axis: target: axis");
  if (s.fault.spec.duration_s != 0.0)
    f.at("duration_s").fail("the step must last to the end (0 or absent): the error is taken over the whole horizon");
  if (!sweep_key.empty() && sweep_key != "magnitude_deg_s")
    f.at(sweep_key).fail("only magnitude_deg_s may be a list in the attitude study");
  const Node mag = f.at("magnitude_deg_s");
  s.magnitudes_deg_s = sweep_key.empty() ? std::vector<double>{s.fault.spec.magnitude_deg_s} : sweep;
  for (std::size_t i = 0; i < s.magnitudes_deg_s.size(); ++i) {
    if (!(s.magnitudes_deg_s[i] > 0.0)) mag.fail("every magnitude must be > 0 (the ratios divide by it)");
    if (i > 0 && !(s.magnitudes_deg_s[i] > s.magnitudes_deg_s[i - 1]))
      mag.fail("the magnitudes must be listed in ascending order, each once");
  }
  // the whole horizon must fit after every onset the window can draw (the onset is the first
  // epoch at or after the drawn time: up to one sample later)
  if (s.fault.onset_end_margin_s < s.horizon_s + 1.0 / s.group.sample_rate_hz) {
    const Node end = f.at("onset_window_s").items()[1];
    end.fail("the onset window ends " + end.text() + " s before the recording's end: it must leave horizon_s (" +
             num(s.horizon_s) + " s) and one sample, so that the error can be taken to the horizon");
  }

  if (auto t = c.opt("report_times_s")) {
    s.report_times_s = ascending_positive(*t, "report time");
    if (!(s.report_times_s.back() < s.horizon_s))
      t->fail("every report time must come before the horizon (" + num(s.horizon_s) + " s, always reported)");
  } else {
    for (double at : {1.0, 5.0})
      if (at < s.horizon_s) s.report_times_s.push_back(at);
  }
  const Node delays = c.at("isolation_delays_s");
  s.isolation_delays_s = ascending_positive(delays, "isolation delay");
  if (!(s.isolation_delays_s.back() <= s.horizon_s))
    delays.fail("every isolation delay must be within the horizon (" + num(s.horizon_s) + " s)");
  if (auto p = c.opt("plot_magnitude_deg_s")) {
    s.plot_magnitude_deg_s = p->positive();
    if (std::find(s.magnitudes_deg_s.begin(), s.magnitudes_deg_s.end(), s.plot_magnitude_deg_s) == s.magnitudes_deg_s.end())
      p->fail("the plotted magnitude must be one of the fault's magnitude_deg_s");
  } else {
    // the default: 10 deg/s when it is swept, else the largest magnitude
    s.plot_magnitude_deg_s = std::find(s.magnitudes_deg_s.begin(), s.magnitudes_deg_s.end(), 10.0) != s.magnitudes_deg_s.end()
                                 ? 10.0
                                 : s.magnitudes_deg_s.back();
  }
  return s;
}

AttitudeStudy load_attitude_study(const std::string& path) {
  return attitude_study_from(Document::load(path).top("attitude_study"));
}

AttitudeStudy parse_attitude_study(const std::string& yaml, const std::string& file, const std::string& base_dir) {
  return attitude_study_from(Document::parse(yaml, file, base_dir).top("attitude_study"));
}

}  // namespace fdi::config
