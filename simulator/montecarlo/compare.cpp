#include "compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>

#include "fdi/plugin_host.hpp"
#include "fdi/simulation/statistics.hpp"
#include "gnuplot.hpp"
#include "tables.hpp"

namespace fdi::mc {
namespace {

double pct(long k, long n) { return n > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : 0.0; }

/// Half-width of the 95 % interval of a mean delay (normal approximation, 1.96 standard
/// errors; the delays of hundreds of runs), 0 with fewer than two.
double delay_half_width(const RunningStats& d) {
  return d.count() > 1 ? 1.96 * d.stddev() / std::sqrt(static_cast<double>(d.count())) : 0.0;
}

std::string plot_key(const CompareRow& r) { return r.fault_type + (r.helper_fault ? "_helper" : ""); }

}  // namespace

std::vector<CompareRow> run_isolation_rows(const config::ExperimentConfig& e, long runs, std::uint64_t seed, int threads,
                                           const ProgressFn& progress) {
  if (e.protocol != config::Protocol::isolation || !e.fault)
    throw std::invalid_argument("experiment '" + e.name + "' is not an isolation experiment (protocol: isolation)");
  const std::vector<double> values = e.sweep_values.empty() ? std::vector<double>{std::nan("")} : e.sweep_values;
  const StrategyFactory factory = make_strategy_factory(e.group);
  std::vector<IsolationTrial> trials;
  std::vector<StrategyFactory> factories;
  for (double v : values) {
    IsolationTrial t;
    t.group = e.group;
    t.trajectory = e.trajectory;
    t.duration_s = e.duration_s;
    t.fault = *e.fault;
    if (!e.sweep_parameter.empty()) config::set_fault_parameter(t.fault, e.sweep_parameter, v);
    trials.push_back(t);
    factories.push_back(factory);
  }
  const auto outcomes = run_isolation_trials(trials, factories, runs, seed, threads, progress);
  std::vector<CompareRow> rows;
  for (std::size_t j = 0; j < trials.size(); ++j) {
    CompareRow r;
    r.experiment = e.name;
    r.strategy = e.group.isolation.plugin;
    r.group = e.group.name;
    r.fault_type = to_string(trials[j].fault.type);
    r.swept_parameter = e.sweep_parameter;
    r.channel = trials[j].fault.channel + 1;
    r.helper_fault = trials[j].fault.channel >= e.group.h.rows();
    r.value = values[j];
    r.summary = summarize_isolation(trials[j], outcomes[j]);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::string> rate_cells(const IsolationSummary& s) {
  return {std::to_string(s.runs),           std::to_string(s.correct),         fmt("%.2f", pct(s.correct, s.runs)),
          fmt("%.2f", 100.0 * s.cp_correct.low), fmt("%.2f", 100.0 * s.cp_correct.high), std::to_string(s.wrong),
          fmt("%.2f", pct(s.wrong, s.runs)), fmt("%.2f", 100.0 * s.cp_wrong.low), fmt("%.2f", 100.0 * s.cp_wrong.high)};
}

CsvTable compare_csv(const std::vector<CompareRow>& rows) {
  CsvTable t;
  t.header = {"experiment", "strategy", "group", "fault_type", "fault_channel", "target", "swept_parameter", "swept_value",
              "n_runs", "correct", "correct_pct", "cp_low_pct", "cp_high_pct", "wrong", "wrong_pct", "wrong_cp_low_pct",
              "wrong_cp_high_pct", "mean_delay_s", "std_delay_s", "delay_ci_low_s", "delay_ci_high_s",
              "estimated_class_correct_pct", "mean_onset_error_s",
              "member_false_exclusion_runs", "false_alarm_runs"};
  for (const auto& r : rows) {
    const auto& s = r.summary;
    std::vector<std::string> row{r.experiment, r.strategy, r.group, r.fault_type, std::to_string(r.channel),
                                 r.helper_fault ? "helper" : "main", r.swept_parameter, fmt("%g", r.value)};
    const auto rates = rate_cells(s);
    row.insert(row.end(), rates.begin(), rates.end());
    row.insert(row.end(), {s.correct ? fmt("%.4f", s.delay_s.mean()) : "",
                      s.correct > 1 ? fmt("%.4f", s.delay_s.stddev()) : "",
                      s.correct > 1 ? fmt("%.4f", s.delay_s.mean() - delay_half_width(s.delay_s)) : "",
                      s.correct > 1 ? fmt("%.4f", s.delay_s.mean() + delay_half_width(s.delay_s)) : "",
                      s.estimated ? fmt("%.2f", pct(s.class_correct, s.estimated)) : "",
                      s.onset_error_s.count() ? fmt("%.4f", s.onset_error_s.mean()) : "",
                      std::to_string(s.member_false_exclusions), std::to_string(s.false_alarm_runs)});
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string compare_markdown(const std::vector<CompareRow>& rows, long runs, std::uint64_t seed) {
  std::ostringstream o;
  o << "Every strategy on the same seeds: " << runs << " runs per row, master seed " << seed
    << ". Correct: the faulty channel isolated after the onset (a helper fault: the helper reported and no main "
       "isolated to the end of the run); wrong: any other channel isolated. Brackets: 95 % Clopper-Pearson. "
       "Delay: from the onset, mean over correct isolations +- the half-width of its 95 % interval (1.96 standard errors). Class: the strategy's fault-type estimate right, over "
       "correct isolations (blank: the strategy makes none).\n\n";
  o << "| strategy | group | fault | channel | value | correct % [95 %] | wrong % [95 %] | mean delay s | class % |\n";
  o << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const auto& s = r.summary;
    o << "| " << r.strategy << " | " << r.group << " | " << r.fault_type << " | " << r.channel
      << (r.helper_fault ? " (helper)" : "") << " | " << (std::isnan(r.value) ? "" : fmt("%g", r.value)) << " | "
      << fmt("%.1f", pct(s.correct, s.runs)) << " [" << fmt("%.1f", 100.0 * s.cp_correct.low) << ", "
      << fmt("%.1f", 100.0 * s.cp_correct.high) << "] | " << fmt("%.1f", pct(s.wrong, s.runs)) << " ["
      << fmt("%.1f", 100.0 * s.cp_wrong.low) << ", " << fmt("%.1f", 100.0 * s.cp_wrong.high) << "] | "
      << (s.correct ? fmt("%.3f", s.delay_s.mean()) : "")
      << (s.correct > 1 ? " +- " + fmt("%.3f", delay_half_width(s.delay_s)) : "") << " | "
      << (s.estimated ? fmt("%.1f", pct(s.class_correct, s.estimated)) : "") << " |\n";
  }
  return o.str();
}

std::vector<std::string> plot_compare(const std::vector<CompareRow>& rows, const std::string& dir) {
  namespace fs = std::filesystem;
  std::map<std::string, std::vector<const CompareRow*>> by_plot;  // fault type -> rows
  for (const auto& r : rows)
    if (!std::isnan(r.value) && r.value > 0) by_plot[plot_key(r)].push_back(&r);
  std::vector<std::string> written;
  const char* colors[] = {"#1060c0", "#d04010", "#209030", "#8030a0", "#c09000", "#008080", "#a02060", "#505050"};
  for (const auto& [key, list] : by_plot) {
    std::vector<std::string> series;  // experiment names, in order of appearance
    for (const auto* r : list)
      if (std::find(series.begin(), series.end(), r->experiment) == series.end()) series.push_back(r->experiment);
    std::string xlabel;
    std::ostringstream g;  // the series go inline as datablocks $s0, $s1, ...
    std::ostringstream data;
    for (std::size_t i = 0; i < series.size(); ++i) {
      std::vector<const CompareRow*> pts;
      for (const auto* r : list)
        if (r->experiment == series[i]) pts.push_back(r);
      std::sort(pts.begin(), pts.end(), [](const CompareRow* a, const CompareRow* b) { return a->value < b->value; });
      std::ostringstream d;
      for (const auto* r : pts) {
        const auto& s = r->summary;
        d << r->value << ' ' << pct(s.correct, s.runs) << ' ' << 100.0 * s.cp_correct.low << ' ' << 100.0 * s.cp_correct.high
          << ' ' << pct(s.wrong, s.runs) << ' ';
        if (s.correct > 0) d << s.delay_s.mean() << '\n';  // no delay: gnuplot skips the point
        else d << "NaN\n";
        xlabel = r->swept_parameter;
      }
      data << "$s" << i << " << EOD\n" << d.str() << "EOD\n";
    }
    const std::string png = (fs::path(dir) / ("compare_" + key + ".png")).string();
    const std::string delay_png = (fs::path(dir) / ("compare_" + key + "_delay.png")).string();
    const bool helper = list.front()->helper_fault;
    std::string type = list.front()->fault_type;
    std::replace(type.begin(), type.end(), '_', ' ');
    const std::string title = type + (helper ? " in the helper: reported, no main isolated" : " in a main sensor");
    std::string xl = xlabel;  // magnitude_deg_s -> magnitude (deg/s)
    for (const auto& [suffix, unit] : {std::pair<std::string, std::string>{"_deg_s2", " (deg/s^2)"}, {"_deg_s", " (deg/s)"}})
      if (xl.size() > suffix.size() && xl.compare(xl.size() - suffix.size(), suffix.size(), suffix) == 0) {
        xl = xl.substr(0, xl.size() - suffix.size()) + unit;
        break;
      }
    std::replace(xl.begin(), xl.end(), '_', ' ');
    g << "set terminal pngcairo size 1200,650 enhanced font 'sans,11'\nset output " << gnuplot_output(png) << "\n";
    g << data.str();
    g << "set grid\nset key outside right top noenhanced\nset logscale x\nset format x '10^{%L}'\n";
    g << "set title " << gnuplot_quote(title + " - correct % (solid, 95% CP band), wrong % (dashed); " +
                                       std::to_string(list.front()->summary.runs) + " runs, same seeds") << "\n";
    g << "set xlabel " << gnuplot_quote(xl) << "\nset ylabel 'isolations (%)'\nset yrange [-2:102]\n";
    g << "plot ";
    for (std::size_t i = 0; i < series.size(); ++i) {
      const std::string f = "$s" + std::to_string(i);
      const char* c = colors[i % (sizeof colors / sizeof *colors)];
      if (i) g << ", \\\n  ";
      g << f << " using 1:3:4 with filledcurves lc rgb '" << c << "' fs transparent solid 0.15 notitle, \\\n  "
        << f << " using 1:2 with linespoints lw 2 pt 7 lc rgb '" << c << "' title " << gnuplot_quote(series[i]) << ", \\\n  "
        << f << " using 1:5 with linespoints lw 1 dt 2 pt 6 lc rgb '" << c << "' notitle";
    }
    g << "\n";
    // and the mean delay of the correct isolations, on a second image
    g << "set output " << gnuplot_output(delay_png) << "\nset logscale y\nset autoscale y\nset format y '%g'\n";
    g << "set title " << gnuplot_quote(title + " - mean delay of the correct isolations, from the onset; " +
                                       std::to_string(list.front()->summary.runs) + " runs, same seeds") << "\n";
    g << "set ylabel 'mean delay (s)'\nplot ";
    for (std::size_t i = 0; i < series.size(); ++i) {
      const char* c = colors[i % (sizeof colors / sizeof *colors)];
      if (i) g << ", \\\n  ";
      g << "$s" << i << " using 1:6 with linespoints lw 2 pt 7 lc rgb '" << c << "' title " << gnuplot_quote(series[i]);
    }
    g << "\n";
    run_gnuplot(g.str(), png + " and " + delay_png);
    written.push_back(delay_png);
    written.push_back(png);
  }
  return written;
}

}  // namespace fdi::mc
