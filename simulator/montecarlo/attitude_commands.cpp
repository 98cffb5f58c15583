// `fdi-montecarlo attitude`: the study (tables, CSV, plots) or, with --figure, one replayed flight.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <thread>

#include "attitude_detail.hpp"
#include "attitude_study.hpp"
#include "commands.hpp"
#include "fdi/model/error.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/recording/recording_io.hpp"
#include "gnuplot.hpp"
#include "real_runner.hpp"

namespace fdi::mc {

using attitude_detail::CleanReplay;
using attitude_detail::CostTracker;
using attitude_detail::deg;
using attitude_detail::FlightTrace;
using attitude_detail::kNaN;
using attitude_detail::num;
using attitude_detail::replay_clean;

namespace {

/// The group's calibration_s (0 when it has none).
double calibration_s(const GroupModel& g) {
  const std::string* c = g.isolation.find("calibration_s");
  return c ? std::strtod(c->c_str(), nullptr) : 0.0;
}

/// The options of --figure against the group: the axis index (0, 1, 2); throws UsageError.
int figure_axis(const AttitudeOptions& o, const GroupModel& g) {
  const int units = static_cast<int>(g.units.size());
  if (o.unit < 1 || o.unit > units)
    throw UsageError("--unit: the group '" + g.name + "' has units 1 to " + std::to_string(units));
  const int axis = o.axis == "x" ? 0 : o.axis == "y" ? 1 : o.axis == "z" ? 2 : -1;
  if (axis < 0) throw UsageError("--axis: expected x, y or z");
  if (!(o.magnitude_deg_s != 0.0) || !std::isfinite(o.magnitude_deg_s)) throw UsageError("--magnitude: a step of M != 0 deg/s");
  const double cal = calibration_s(g);
  if (!(o.onset_s >= cal))
    throw UsageError("--onset: at or after the strategy's calibration (" + num("%g", cal) +
                     " s): a fault injected while it calibrates would be learnt as normal");
  return axis;
}

/// The flight of --figure, read with the study's format; throws UsageError when the onset is past its end.
Recording figure_recording(const AttitudeOptions& o, const config::AttitudeStudy& s) {
  const recording::RecordingFormat& format = s.format ? *s.format : s.recordings.front().format;
  Recording rec = recording::load_recording(format, o.figure);
  check_recording_fits(s.group, rec);
  if (!(o.onset_s < rec.duration_s()))
    throw UsageError("--onset: the recording '" + rec.name + "' lasts " + num("%.2f", rec.duration_s()) + " s");
  return rec;
}

/// The flight replayed with the step of --figure (and once without it, the twin of (c)).
FlightTrace replay_flight(const GroupModel& g, const Recording& rec, const AttitudeOptions& o, int axis) {
  const int units = static_cast<int>(g.units.size());
  const StrategyFactory factory = make_strategy_factory(g);
  const double dt = g.dt_s();
  RecordingFault f;
  f.spec.type = FaultType::step;
  f.spec.magnitude_deg_s = o.magnitude_deg_s;
  f.spec.onset_s = o.onset_s;
  f.target = FaultTarget::axis;
  f.unit = o.unit - 1;
  f.axis = axis;
  const long onset_k = onset_index(o.onset_s, dt);
  const CleanReplay twin = replay_clean(g, rec, factory, 1);
  CostTracker t(g, f.unit, {}, {}, dt);
  FlightTrace tr;
  tr.group = &g;
  tr.recording = &rec;
  tr.unit = f.unit;
  tr.axis = o.axis;
  tr.magnitude_deg_s = o.magnitude_deg_s;
  tr.onset_k = onset_k;
  auto& rate = tr.rate;
  auto& stat = tr.stat;
  auto& thr = tr.thr;
  auto& diff = tr.diff;
  auto& err = tr.err;
  rate.resize(static_cast<std::size_t>(rec.epochs));  // up to 4 units drawn
  stat.assign(static_cast<std::size_t>(rec.epochs), kNaN);
  thr = stat;
  diff = stat;
  err.resize(static_cast<std::size_t>(rec.epochs));
  RecordingTrialOptions opt;
  opt.stop_at_first_isolation = false;
  opt.on_epoch = [&](long k, const double* raw, const double* cl, const std::uint8_t* present, const PipelineOutput& out) {
    const auto ku = static_cast<std::size_t>(k);
    double others = 0.0;
    int n_others = 0;
    for (int u = 0; u < units; ++u) {
      const auto c = static_cast<std::size_t>(g.units[static_cast<std::size_t>(u)].first_channel + axis);
      if (u < 4) rate[ku][static_cast<std::size_t>(u)] = present[c] ? raw[c] : kNaN;
      if (u != f.unit && present[c]) {
        others += raw[c];
        ++n_others;
      }
    }
    const auto fc = static_cast<std::size_t>(g.units[static_cast<std::size_t>(f.unit)].first_channel + axis);
    if (present[fc] && n_others) diff[ku] = raw[fc] - others / n_others;
    if (out.ready) {
      stat[ku] = out.statistic_deg_s;
      thr[ku] = out.threshold;
    }
    if (k < onset_k) {
      t.hold(raw, cl, present);
      for (auto& e : err[ku]) e = kNaN;
      return;
    }
    t.step(raw, cl, present, out.estimate_deg_s, twin.estimate[ku]);
    for (int e = 0; e < kAttitudeEstimators; ++e) err[ku][static_cast<std::size_t>(e)] = t.error_deg(e);
  };
  tr.outcome = run_recording_trial(g, rec, factory(), f, 1, opt);
  return tr;
}

/// What --figure prints: the isolation and each estimator's error after the onset (Markdown).
std::string flight_summary(const FlightTrace& t) {
  const GroupModel& g = *t.group;
  const Recording& rec = *t.recording;
  const RecordingOutcome& out = t.outcome;
  const double dt = g.dt_s();
  const long onset_k = t.onset_k;
  const auto& err = t.err;
  const std::string uname = g.units[static_cast<std::size_t>(t.unit)].name;
  std::ostringstream md;
  md << "Flight " << rec.name << " (" << num("%.1f", rec.duration_s()) << " s): a step of " << num("%g", t.magnitude_deg_s)
     << " deg/s on " << uname << " " << t.axis << " from " << num("%.3f", static_cast<double>(onset_k) * dt) << " s. ";
  if (out.isolate_k >= onset_k) {
    std::string ch;
    for (int c : out.first_isolated) ch += (ch.empty() ? "" : ", ") + std::to_string(c + 1);
    md << (out.correct ? "Isolated (correct)" : "Isolated WRONG") << " at " << num("%.3f", static_cast<double>(out.isolate_k) * dt)
       << " s, " << num("%.3f", static_cast<double>(out.isolate_k - onset_k) * dt) << " s after the onset (channel(s) " << ch
       << ").\n";
  } else {
    md << "Not isolated after the onset.\n";
  }
  if (out.false_alarm) md << "An alarm before the onset.\n";
  md << "\n| estimator |";
  std::vector<double> at_s;
  for (double ts : {1.0, 5.0, 10.0, 20.0})
    if (onset_k + std::lround(ts / dt) <= rec.epochs) at_s.push_back(ts);
  for (double ts : at_s) md << " at " << num("%g", ts) << " s |";
  md << " at the end (" << num("%.1f", rec.duration_s() - static_cast<double>(onset_k) * dt) << " s) |\n|---|";
  for (std::size_t i = 0; i <= at_s.size(); ++i) md << "---|";
  md << "\n";
  for (int e = 0; e < kAttitudeEstimators; ++e) {
    md << "| " << estimator_label(e) << " |";
    for (double ts : at_s)
      md << " " << deg(err[static_cast<std::size_t>(onset_k + std::lround(ts / dt) - 1)][static_cast<std::size_t>(e)]) << " |";
    md << " " << deg(err.back()[static_cast<std::size_t>(e)]) << " |\n";
  }
  return md.str();
}

int cmd_figure(const AttitudeOptions& o, const config::AttitudeStudy& s, const std::string& dir) {
  namespace fs = std::filesystem;
  const int axis = figure_axis(o, s.group);
  const std::string png = (fs::path(dir) / "real_flight_step.png").string();
  if (const std::string why = gnuplot_output_problem(png); !why.empty()) throw UsageError("--out-dir: " + why);
  std::error_code ec;
  fs::create_directories(dir, ec);
  const Recording rec = figure_recording(o, s);
  const FlightTrace trace = replay_flight(s.group, rec, o, axis);
  const std::string text = flight_summary(trace);
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
  attitude_detail::plot_flight(trace, png);
  if (!o.quiet) std::fprintf(stderr, "wrote %s\n", png.c_str());
  return 0;
}

}  // namespace

int cmd_attitude(const AttitudeOptions& o) {
  const config::AttitudeStudy s = config::load_attitude_study(o.file);
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string fig_dir = o.figures_dir.empty() ? o.out_dir : o.figures_dir;
  if (!o.figure.empty()) {
    if (fig_dir.empty()) throw UsageError("--figure writes real_flight_step.png: give --out-dir or --figures-dir");
    return cmd_figure(o, s, fig_dir);
  }
  if (o.unit || !o.axis.empty() || o.magnitude_deg_s != 0.0 || o.onset_s >= 0.0)
    throw UsageError("--unit, --axis, --magnitude and --onset go with --figure");
  namespace fs = std::filesystem;
  if (!fig_dir.empty())
    if (const std::string why = gnuplot_output_problem((fs::path(fig_dir) / (s.name + ".png")).string()); !why.empty())
      throw UsageError("--figures-dir: " + why);
  const StrategyFactory factory = make_strategy_factory(s.group);  // fails before the recordings are read
  const double t0 = monotonic_seconds();
  const FittingRecordings loaded = load_fitting_recordings(s.recordings, s.group, &s.fault, s.fault_source, "attitude_study", threads);
  const std::vector<Recording>& recs = loaded.recordings;
  if (!o.quiet) {
    double d = 0.0;
    for (const auto& r : recs) d += r.duration_s();
    std::fprintf(stderr, "attitude study %s: %zu recording(s), %.1f min of data, loaded in %.2f s; %zu skipped\n", s.name.c_str(),
                 recs.size(), d / 60.0, monotonic_seconds() - t0, loaded.skipped.size());
  }
  std::fputs(skipped_lines(loaded.skipped, "  ").c_str(), stderr);  // also with --quiet: a run left out is news
  ProgressBar bar("attitude " + s.name);
  const AttitudeResult res = run_attitude_study(s, recs, factory, threads, o.quiet ? ProgressFn{} : ProgressFn(std::ref(bar)));
  if (!o.quiet) bar.finish();
  std::vector<std::string> plots, links;
  if (!fig_dir.empty()) {
    std::error_code ec;
    fs::create_directories(fig_dir, ec);
    plots = plot_attitude(s, res, fig_dir);
    const fs::path base = fs::absolute(o.out_dir.empty() ? fs::path(".") : fs::path(o.out_dir));
    for (const auto& p : plots) links.push_back(fs::absolute(p).lexically_normal().lexically_relative(base.lexically_normal()).string());
  }
  std::string md = attitude_markdown(s, res, links);
  char timing[512];
  std::snprintf(timing, sizeof timing,
                "\nElapsed %.1f s on %d thread(s) (%.1f s of CPU): %ld replays, %.0f s of data replayed (%.0fx real time "
                "per thread).\n",
                res.wall_s, res.threads, res.cpu_s, res.replays, res.data_s,
                res.wall_s > 0.0 ? res.data_s / res.wall_s / res.threads : 0.0);
  md += timing;
  std::fwrite(md.data(), 1, md.size(), stdout);
  std::fflush(stdout);
  if (!o.out_dir.empty()) {
    write_text_file((fs::path(o.out_dir) / (s.name + ".md")).string(), md);
    write_text_file((fs::path(o.out_dir) / (s.name + "_runs.csv")).string(), attitude_runs_csv(s, res).to_string());
    write_text_file((fs::path(o.out_dir) / (s.name + "_drop.csv")).string(), attitude_drop_csv(s, res).to_string());
  }
  return 0;
}

}  // namespace fdi::mc