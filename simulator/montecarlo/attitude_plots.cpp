// The attitude study's figures (gnuplot): error vs time and the drop sweep (plot_attitude), and
// one replayed flight (plot_flight, `attitude --figure`).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "attitude_detail.hpp"
#include "attitude_study.hpp"
#include "gnuplot.hpp"

namespace fdi::mc {

using attitude_detail::errors_at;
using attitude_detail::kNaN;
using attitude_detail::max_of;
using attitude_detail::median;
using attitude_detail::num;
using attitude_detail::runs_of;

std::vector<std::string> plot_attitude(const config::AttitudeStudy& s, const AttitudeResult& r, const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string time_png = (fs::path(dir) / (s.name + "_error_vs_time.png")).string();
  const std::string drop_png = (fs::path(dir) / (s.name + "_drop_sweep.png")).string();
  const char* colors[] = {"#d04010", "#1060c0", "#209030", "#8030a0", "#c09000", "#008080"};
  std::ostringstream g;
  g << "set terminal pngcairo size 1100,650 enhanced font 'sans,11'\n";

  // error vs time after the onset, at the plotted magnitude: median (solid) and max (dashed)
  const auto mit = std::find(s.magnitudes_deg_s.begin(), s.magnitudes_deg_s.end(), s.plot_magnitude_deg_s);
  const auto m = static_cast<std::size_t>(mit - s.magnitudes_deg_s.begin());
  const auto runs = runs_of(s, r, m);
  const long every = std::max(1L, std::lround(0.05 / r.dt_s));  // 20 points per second
  g << "$t << EOD\n";
  for (long n = every; n <= r.horizon_n; n += every) {
    g << static_cast<double>(n) * r.dt_s;
    for (int e = 0; e < kAttitudeEstimators; ++e) {
      const auto v = errors_at(runs, e, n);
      g << ' ' << std::max(1e-4, median(v)) << ' ' << std::max(1e-4, max_of(v));
    }
    g << '\n';
  }
  g << "EOD\n";
  const double mag = s.plot_magnitude_deg_s;
  const double units = static_cast<double>(s.group.units.size());
  g << "set output " << gnuplot_output(time_png) << "\n";
  g << "set grid\nset key top left noenhanced\nset logscale y\nset format y '%g'\nset yrange [0.01:*]\n";
  g << "set xlabel 'time after the onset (s)'\nset ylabel 'attitude error vs the fault-free twin (deg)'\n";
  g << "set title " << gnuplot_quote("Step of " + num("%g", mag) + " deg/s on one unit axis, " + std::to_string(runs.size()) +
                                     " runs on " + std::to_string(r.recordings.size()) +
                                     " recorded flights: median (solid) and max (dashed) over the runs")
    << "\n";
  std::vector<double> delays;
  for (const auto* run : runs)
    if (run->correct) delays.push_back(static_cast<double>(run->isolate_k - run->onset_k) * r.dt_s);
  if (const double md = median(delays); !std::isnan(md))
    g << "set arrow 1 from " << md << ", graph 0 to " << md << ", graph 1 nohead lc rgb '#209030' dt 3\n"
      << "set label 1 " << gnuplot_quote(" (c) isolated: median " + num("%.2f", md) + " s") << " at " << md
      << ", graph 0.04 left tc rgb '#209030'\n";
  g << "plot ";
  for (int e = 0; e < kAttitudeEstimators; ++e) {
    const char* c = colors[e];
    g << (e ? ", \\\n  " : "") << "$t using 1:" << 2 + 2 * e << " with lines lw 2 lc rgb '" << c << "' title "
      << gnuplot_quote(estimator_label(e)) << ", \\\n  $t using 1:" << 3 + 2 * e << " with lines lw 1 dt 2 lc rgb '" << c
      << "' notitle";
  }
  g << ", \\\n  " << mag << " * x with lines lw 1 dt 3 lc rgb '#808080' title 'M t', \\\n  " << mag / units
    << " * x with lines lw 1 dt 4 lc rgb '#a0a0a0' title 'M t / " << units << "'\n";

  // (d): error at the horizon vs M x d, every run, log-log, with the 1/units line
  g << "set output " << gnuplot_output(drop_png) << "\n";
  for (std::size_t mi = 0; mi < s.magnitudes_deg_s.size(); ++mi) {
    g << "$d" << mi << " << EOD\n";
    for (const auto* run : runs_of(s, r, mi))
      for (std::size_t d = 0; d < s.isolation_delays_s.size(); ++d)
        g << s.magnitudes_deg_s[mi] * s.isolation_delays_s[d] << ' ' << std::max(1e-4, run->drop_deg[d]) << '\n';
    g << "EOD\n";
  }
  g << "$all << EOD\n";
  for (std::size_t mi = 0; mi < s.magnitudes_deg_s.size(); ++mi)
    for (const auto* run : runs_of(s, r, mi))
      for (std::size_t d = 0; d < s.isolation_delays_s.size(); ++d)
        g << s.magnitudes_deg_s[mi] * s.isolation_delays_s[d] << ' ' << std::max(1e-4, run->drop_vs_all_deg[d]) << '\n';
  g << "EOD\n";
  g << "unset arrow\nunset label\nset key top left noenhanced\nset logscale xy\nset autoscale\nset format x '%g'\nset format y '%g'\n";
  g << "set xlabel 'magnitude x isolation delay, M x d (deg)'\nset ylabel 'attitude error at the horizon (deg)'\n";
  g << "set title " << gnuplot_quote("(d) bias-corrected mean, faulty unit dropped d s after the onset (d = " + [&] {
    std::string l;
    for (double d : s.isolation_delays_s) l += (l.empty() ? "" : ", ") + num("%g", d);
    return l;
  }() + " s): every run at " + num("%g", s.horizon_s) + " s") << "\n";
  g << "plot $all using 1:2 with points pt 6 ps 0.8 lc rgb '#a0a0a0' title 'against the clean mean of all the units'";
  for (std::size_t mi = 0; mi < s.magnitudes_deg_s.size(); ++mi)
    g << ", \\\n  " << "$d" << mi << " using 1:2 with points pt 7 ps 0.6 lc rgb '"
      << colors[mi % (sizeof colors / sizeof *colors)] << "' title " << gnuplot_quote(num("%g deg/s", s.magnitudes_deg_s[mi]) + " (its clean twin)");
  g << ", \\\n  x / " << units << " with lines lw 1 dt 2 lc rgb '#404040' title 'M d / " << units << "'\n";
  run_gnuplot(g.str(), time_png + " and " + drop_png);
  return {time_png, drop_png};
}

namespace attitude_detail {

void plot_flight(const FlightTrace& t, const std::string& png) {
  const GroupModel& g = *t.group;
  const Recording& rec = *t.recording;
  const double dt = g.dt_s();
  const int units = static_cast<int>(g.units.size());
  const std::string uname = g.units[static_cast<std::size_t>(t.unit)].name;
  const long onset_k = t.onset_k;
  const auto& rate = t.rate;
  const auto& stat = t.stat;
  const auto& thr = t.thr;
  const auto& diff = t.diff;
  const auto& err = t.err;
  // the step hides in the vibration (the units differ by 2-10 deg/s rms sample to sample): the
  // difference also averaged over 0.5 s, centred
  std::vector<double> smooth(diff.size(), kNaN);
  {
    const long half = std::max(1L, std::lround(0.25 / dt));
    double sum = 0.0;
    long count = 0;
    const auto len = static_cast<long>(diff.size());
    for (long k = -half; k < len; ++k) {
      const long in = k + half, gone = k - half - 1;
      if (in < len && !std::isnan(diff[static_cast<std::size_t>(in)])) {
        sum += diff[static_cast<std::size_t>(in)];
        ++count;
      }
      if (gone >= 0 && !std::isnan(diff[static_cast<std::size_t>(gone)])) {
        sum -= diff[static_cast<std::size_t>(gone)];
        --count;
      }
      if (k >= 0 && count > 0) smooth[static_cast<std::size_t>(k)] = sum / static_cast<double>(count);
    }
  }

  // the figure: panels sharing the time axis
  std::ostringstream gp;
  gp << "$f << EOD\n";
  auto v = [](double x) { return std::isnan(x) ? std::string("NaN") : num("%.6g", x); };
  for (long k = 0; k < rec.epochs; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    gp << num("%.5f", static_cast<double>(k) * dt);
    for (int u = 0; u < 4; ++u) gp << ' ' << (u < units ? v(rate[ku][static_cast<std::size_t>(u)]) : "NaN");
    gp << ' ' << v(diff[ku]) << ' ' << v(stat[ku] > 0.0 ? stat[ku] : kNaN) << ' ' << v(thr[ku] > 0.0 ? thr[ku] : kNaN);
    gp << ' ' << v(smooth[ku]);
    for (int e = 0; e < kAttitudeEstimators; ++e) {
      const double x = err[ku][static_cast<std::size_t>(e)];
      gp << ' ' << v(std::isnan(x) || x <= 0.0 ? kNaN : x);
    }
    gp << '\n';
  }
  gp << "EOD\n";
  const double onset_t = static_cast<double>(onset_k) * dt;
  const double iso_t = t.outcome.isolate_k >= 0 ? static_cast<double>(t.outcome.isolate_k) * dt : kNaN;
  gp << "set terminal pngcairo size 1200,1400 enhanced font 'sans,11'\nset output " << gnuplot_output(png) << "\n";
  gp << "set multiplot layout 4,1 title " << gnuplot_quote(
      rec.name + ": a step of " + num("%g", t.magnitude_deg_s) + " deg/s on " + uname + " " + t.axis + " at " +
      num("%g", onset_t) + " s" +
      (std::isnan(iso_t) ? std::string(", not isolated")
                         : ", isolated at " + num("%.2f", iso_t) + " s (+" + num("%.2f", iso_t - onset_t) + " s)"))
     << " noenhanced\n";
  gp << "set grid\nset lmargin 12\nset rmargin 4\nset key top left horizontal noenhanced\nset xrange [0:" << rec.duration_s()
     << "]\n";
  // the onset (grey) and the isolation (red) on every panel
  gp << "set arrow 1 from " << onset_t << ", graph 0 to " << onset_t << ", graph 1 nohead lc rgb '#606060' dt 2 lw 1.5\n";
  if (!std::isnan(iso_t))
    gp << "set arrow 2 from " << iso_t << ", graph 0 to " << iso_t << ", graph 1 nohead lc rgb '#d00000' lw 1.5\n";
  const char* colors[] = {"#1060c0", "#209030", "#8030a0", "#c09000"};
  gp << "set ylabel " << gnuplot_quote("rate " + t.axis + " (deg/s)") << "\nset format x ''\n";
  gp << "plot ";
  std::vector<int> order;
  for (int u = 0; u < std::min(units, 4); ++u)
    if (u != t.unit) order.push_back(u);
  if (t.unit < 4) order.push_back(t.unit);  // on top
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int u = order[i];
    const bool faulty = u == t.unit;
    gp << (i ? ", \\\n  " : "") << "$f using 1:" << 2 + u << " with lines lw " << (faulty ? 1.5 : 1) << " lc rgb '"
       << (faulty ? "#d04010" : colors[u]) << "' title "
       << gnuplot_quote(g.units[static_cast<std::size_t>(u)].name + " " + t.axis + (faulty ? " (faulty)" : ""));
  }
  gp << "\n";
  gp << "set ylabel " << gnuplot_quote(uname + " " + t.axis + " - others' mean (deg/s)") << "\n";
  gp << "plot $f using 1:6 with lines lw 1 lc rgb '#f0a080' title "
     << gnuplot_quote(uname + " " + t.axis + " minus the mean of the other units' " + t.axis) << ", \\\n  $f using 1:9 with lines lw 2 lc rgb '#a02000' title 'the same, 0.5 s average', \\\n  0 with lines lc rgb '#404040' notitle\n";
  gp << "set ylabel 'detection statistic'\nset logscale y\nset format y '%g'\n";
  gp << "plot $f using 1:7 with lines lw 1 lc rgb '#1060c0' title 'statistic (" << g.isolation.plugin
     << ")', \\\n  $f using 1:8 with lines lw 2 dt 2 lc rgb '#d00000' title 'threshold'\n";
  gp << "set ylabel 'attitude error (deg, at most 180)'\nset xlabel 'time (s)'\nset format x '%g'\nset yrange [1e-3:*]\n";
  const char* ecolors[] = {"#d04010", "#1060c0", "#209030"};
  gp << "plot ";
  for (int e = 0; e < kAttitudeEstimators; ++e)
    gp << (e ? ", \\\n  " : "") << "$f using 1:" << 10 + e << " with lines lw 2 lc rgb '" << ecolors[e] << "' title "
       << gnuplot_quote(estimator_label(e));
  gp << "\nunset multiplot\n";
  run_gnuplot(gp.str(), png);
}

}  // namespace attitude_detail

}  // namespace fdi::mc
