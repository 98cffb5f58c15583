// The fdi-montecarlo commands (the command line is parsed in main.cpp).
#include "commands.hpp"
#include "csv.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "compare.hpp"
#include "fdi/paths.hpp"
#include "experiment_config.hpp"
#include "validate_config.hpp"
#include "fdi/simulation/statistics.hpp"
#include "gnuplot.hpp"
#include "real_runner.hpp"
#include "runner.hpp"
#include "tables.hpp"

namespace fdi::mc {
namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // run-time failure, or --check found a mismatch

std::string find_configs_dir(const Options& o) {
  std::vector<std::string> candidates;
  if (!o.configs.empty()) candidates.push_back(o.configs);
  for (const auto& d : fdi::paths::config_dirs()) candidates.push_back(d);  // $FDI_CONFIG_DIR, then beside the executable
  std::string looked;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(fs::path(c) / "groups", ec)) return c;
    looked += (looked.empty() ? "" : ", ") + c;
  }
  throw UsageError("cannot find the configs directory (looked in " + (looked.empty() ? std::string("nothing") : looked) +
                   "; give --configs DIR or set FDI_CONFIG_DIR)");
}

void write_output(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    return;
  }
  write_text_file(path, text);
}

/// A plot file gnuplot cannot be given is a usage error, found before the runs, not after.
void check_plot_path(const char* option, const std::string& path) {
  const std::string problem = gnuplot_output_problem(path);
  if (!problem.empty()) throw UsageError(std::string(option) + ": " + problem);
}

std::string file_id(const std::string& id) {
  std::string s = id;
  for (auto& ch : s)
    if (ch == '.') ch = '_';
  return s;
}

int run_isolation_experiment(const Options& o, const config::ExperimentConfig& e, long runs, std::uint64_t seed) {
  mc::ProgressBar bar("experiment " + e.name);
  const auto rows = mc::run_isolation_rows(e, runs, seed, o.threads, std::ref(bar));
  bar.finish();
  mc::CsvTable out;
  out.header = {"experiment", "strategy", "fault_type", "swept_parameter", "swept_value", "n_runs", "correct",
                "correct_isolation_pct", "cp_low_pct", "cp_high_pct", "wrong", "wrong_isolation_pct", "wrong_cp_low_pct",
                "wrong_cp_high_pct", "mean_delay_s", "std_delay_s", "mean_magnitude_at_isolation_deg_s", "strategy_errors",
                "estimated_class_correct_pct", "class_cp_low_pct", "class_cp_high_pct", "mean_onset_error_s",
                "member_false_exclusion_runs", "false_alarm_runs", "false_alarm_cp_low_pct", "false_alarm_cp_high_pct"};
  if (!o.quiet)
    std::fprintf(stderr, "%-14s %8s %26s %26s %10s %10s\n", "swept value", "runs", "correct % [95% CP]", "wrong % [95% CP]", "delay s",
                 "class ok %");
  for (const auto& r : rows) {
    const IsolationSummary& s = r.summary;
    const double n = static_cast<double>(s.runs);
    const std::string sv = e.sweep_parameter.empty() ? "" : mc::fmt("%g", r.value);
    std::string cls, cls_lo, cls_hi;  // the strategy's fault-class estimates, when it makes them
    if (s.estimated > 0) {
      const Interval ci = clopper_pearson(s.class_correct, s.estimated);
      cls = mc::fmt("%.2f", 100.0 * static_cast<double>(s.class_correct) / static_cast<double>(s.estimated));
      cls_lo = mc::fmt("%.2f", 100.0 * ci.low);
      cls_hi = mc::fmt("%.2f", 100.0 * ci.high);
    }
    std::vector<std::string> row{e.name, r.strategy, r.fault_type, e.sweep_parameter, sv};
    const auto rates = mc::rate_cells(s);
    row.insert(row.end(), rates.begin(), rates.end());
    row.insert(row.end(), {s.correct ? mc::fmt("%.5f", s.delay_s.mean()) : "", s.correct > 1 ? mc::fmt("%.5f", s.delay_s.stddev()) : "",
                        s.magnitude_at_isolation_deg_s.count() ? mc::fmt("%.4E", s.magnitude_at_isolation_deg_s.mean()) : "",
                        std::to_string(s.strategy_errors), cls, cls_lo, cls_hi,
                        s.onset_error_s.count() ? mc::fmt("%.5f", s.onset_error_s.mean()) : "",
                        std::to_string(s.member_false_exclusions), std::to_string(s.false_alarm_runs),
                        mc::fmt("%.2f", 100.0 * s.cp_false_alarm.low), mc::fmt("%.2f", 100.0 * s.cp_false_alarm.high)});
    out.rows.push_back(std::move(row));
    if (!o.quiet && s.false_alarm_runs > 0)
      std::fprintf(stderr, "  (%ld run(s) raised an alarm before the onset)\n", s.false_alarm_runs);
    if (!o.quiet && s.member_false_exclusions > 0)
      std::fprintf(stderr, "  (%ld run(s) excluded a healthy cluster member)\n", s.member_false_exclusions);
    if (!o.quiet)
      std::fprintf(stderr, "%-14s %8ld %8.2f [%6.2f, %6.2f] %8.2f [%6.2f, %6.2f] %10s %10s\n", sv.empty() ? "-" : sv.c_str(), s.runs,
                   100.0 * static_cast<double>(s.correct) / n, 100.0 * s.cp_correct.low, 100.0 * s.cp_correct.high, 100.0 * static_cast<double>(s.wrong) / n,
                   100.0 * s.cp_wrong.low, 100.0 * s.cp_wrong.high, s.correct ? mc::fmt("%.4f", s.delay_s.mean()).c_str() : "", cls.c_str());
  }
  write_output(o.out, out.to_string());
  return kExitOk;
}

}  // namespace

int cmd_list() {
  std::printf("%-6s %-16s %-10s %8s %8s  %s\n", "table", "protocol", "group", "run (s)", "onset", "thesis file");
  for (const auto& s : mc::table_specs()) {
    const char* names[] = {"false_alarm", "step_detection", "ramp_detection", "wrong_isolation", "step_isolation", "ramp_isolation"};
    const char* k = names[static_cast<int>(s.kind)];
    std::printf("%-6s %-16s %-10s %8.0f %8.0f  %s\n", s.id.c_str(), k, s.group.c_str(), s.duration_s, s.onset_s, s.file.c_str());
  }
  return kExitOk;
}

int cmd_reproduce(const Options& o) {
  const std::string& id = o.table_id;
  std::vector<const mc::TableSpec*> specs;
  if (id == "all") {
    if (!o.out.empty() || !o.plot.empty()) throw UsageError("reproduce all writes one file per table: use --out-dir DIR");
    for (const auto& s : mc::table_specs()) specs.push_back(&s);
  } else {
    const mc::TableSpec* s = mc::find_table(id);
    if (!s) throw UsageError("unknown table '" + id + "'; reproducible tables: see 'fdi-montecarlo list'");
    specs.push_back(s);
  }
  if (!o.plot.empty()) check_plot_path("--plot", o.plot);
  if (!o.out_dir.empty()) check_plot_path("--out-dir", o.out_dir + "/table.png");
  const std::string configs = o.group.empty() ? find_configs_dir(o) : "";
  long mismatches = 0;
  for (const auto* spec : specs) {
    const std::string group_file = o.group.empty() ? configs + "/groups/" + spec->group + ".yaml" : o.group;
    const GroupModel group = config::load_group(group_file);
    mc::TableSpec run_spec = *spec;
    if (!o.trajectory.empty() && run_spec.kind != mc::TableKind::false_alarm)
      run_spec.trajectory = o.trajectory == "zero" ? Trajectory::Kind::zero : Trajectory::Kind::thesis_eq_4_1;
    mc::ProgressBar bar("table " + spec->id);
    auto rep = mc::reproduce_table(run_spec, group, o.runs, o.seed, o.threads, std::ref(bar));
    bar.finish();
    const std::string csv = rep.ours.to_string();
    if (!o.out_dir.empty()) {
      write_output(o.out_dir + "/table_" + file_id(spec->id) + ".csv", csv);
      mc::plot_reproduction(rep, o.out_dir + "/table_" + file_id(spec->id) + ".png");
    } else {
      write_output(o.out, csv);
      if (!o.plot.empty()) mc::plot_reproduction(rep, o.plot);
    }
    if (!o.quiet) mc::print_comparison(rep, stderr);
    mismatches += rep.unexplained_mismatches();
  }
  if (specs.size() > 1 && !o.quiet) std::fprintf(stderr, "\n%zu tables, %ld unexplained mismatches\n", specs.size(), mismatches);
  return (o.check && mismatches > 0) ? kExitFailure : kExitOk;
}

int cmd_compare(const Options& o) {
  if (o.positional.empty()) throw UsageError("compare needs at least one isolation experiment FILE");
  std::vector<config::ExperimentConfig> exps;
  for (const auto& f : o.positional) {
    exps.push_back(config::load_experiment(f));
    if (exps.back().real_data()) throw UsageError("compare runs simulated experiments; " + f + " replays recordings (use run)");
    if (exps.back().protocol != config::Protocol::isolation)
      throw UsageError("compare runs isolation experiments; " + f + " has another protocol");
  }
  // the same seeds for every strategy: the first file's (or --seed / --runs), and a file that
  // says otherwise is an error rather than a silent override
  const std::uint64_t seed = o.seed_given ? o.seed : exps.front().seed;
  const long runs = o.runs_given ? o.runs : exps.front().runs;
  for (std::size_t i = 1; i < exps.size(); ++i) {
    if (!o.seed_given && exps[i].seed != seed)
      throw UsageError(o.positional[i] + " has seed " + std::to_string(exps[i].seed) + ", " + o.positional[0] + " " +
                  std::to_string(seed) + ": compare runs every strategy on the same seeds (give --seed to override)");
    if (!o.runs_given && exps[i].runs != runs)
      throw UsageError(o.positional[i] + " has " + std::to_string(exps[i].runs) + " runs, " + o.positional[0] + " " +
                  std::to_string(runs) + " (give --runs to override)");
  }
  if (!o.out_dir.empty()) check_plot_path("--out-dir", o.out_dir + "/compare.png");
  std::vector<mc::CompareRow> rows;
  for (const auto& e : exps) {
    mc::ProgressBar bar("compare " + e.name);
    auto part = mc::run_isolation_rows(e, runs, seed, o.threads, std::ref(bar));
    bar.finish();
    if (!o.quiet) std::fprintf(stderr, "compare: %s (%s, %zu values) done\n", e.name.c_str(), e.group.isolation.plugin.c_str(), part.size());
    rows.insert(rows.end(), part.begin(), part.end());
  }
  const std::string csv = mc::compare_csv(rows).to_string();
  const std::string md = mc::compare_markdown(rows, runs, seed);
  if (o.out_dir.empty()) {
    write_output(o.out, csv);
    if (!o.quiet) std::fputs(md.c_str(), stderr);
    return kExitOk;
  }
  write_output(o.out_dir + "/compare.csv", csv);
  write_output(o.out_dir + "/compare.md", md);
  const auto pngs = mc::plot_compare(rows, o.out_dir);
  if (!o.quiet) {
    std::fputs(md.c_str(), stderr);
    std::fprintf(stderr, "wrote %s/compare.csv, compare.md and %zu plot(s)\n", o.out_dir.c_str(), pngs.size());
  }
  return kExitOk;
}

int cmd_run(const Options& o) {
  if (o.config.empty()) throw UsageError("run needs --config FILE");
  config::ExperimentConfig e = config::load_experiment(o.config);
  if (e.real_data()) return cmd_run_real(o, e);  // recordings instead of simulated sensors
  if (!o.calibration_out.empty()) throw UsageError("--calibration-out goes with a real-data experiment (recordings:)");
  const long runs = o.runs_given ? o.runs : e.runs;
  const std::uint64_t seed = o.seed_given ? o.seed : e.seed;
  std::vector<DetectionTrial> trials;
  std::vector<double> values = e.sweep_values.empty() ? std::vector<double>{std::nan("")} : e.sweep_values;
  for (double v : values) {
    DetectionTrial t;
    t.group = e.group;
    t.trajectory = e.trajectory;
    t.duration_s = e.duration_s;
    t.taus_deg_s = e.taus_deg_s;
    if (e.fault) {
      FaultSpec f = *e.fault;
      if (!e.sweep_parameter.empty()) config::set_fault_parameter(f, e.sweep_parameter, v);
      t.fault = f;
    }
    trials.push_back(std::move(t));
  }
  if (e.protocol == config::Protocol::isolation) return run_isolation_experiment(o, e, runs, seed);
  mc::ProgressBar bar("experiment " + e.name);
  const auto outcomes = mc::run_trials(trials, runs, seed, o.threads, std::ref(bar));
  bar.finish();
  mc::CsvTable out;
  out.header = {"experiment", "protocol", "fault_type", "swept_parameter", "swept_value", "tau_deg_s", "n_runs",
                "detections", "rate_pct", "cp_low_pct", "cp_high_pct", "mean_delay_s", "std_delay_s",
                "mean_magnitude_at_detection_deg_s", "pre_onset_alarm_runs"};
  if (!o.quiet) std::fprintf(stderr, "%-14s %-10s %8s %26s %10s\n", "swept value", "tau", "runs", "rate % [95% CP]", "delay s");
  for (std::size_t j = 0; j < trials.size(); ++j) {
    for (std::size_t k = 0; k < e.taus_deg_s.size(); ++k) {
      const DetectionSummary s = summarize_detection(trials[j], outcomes[j], k);
      const bool any = s.detections > 0 && e.fault;
      out.rows.push_back({e.name, e.protocol == config::Protocol::false_alarm ? "false_alarm" : "detection",
                          e.fault ? to_string(e.fault->type) : "none", e.sweep_parameter,
                          e.sweep_parameter.empty() ? "" : mc::fmt("%g", values[j]), mc::fmt("%g", e.taus_deg_s[k]),
                          std::to_string(s.runs), std::to_string(s.detections), mc::fmt("%.2f", 100.0 * s.rate()),
                          mc::fmt("%.2f", 100.0 * s.cp.low), mc::fmt("%.2f", 100.0 * s.cp.high),
                          any ? mc::fmt("%.5f", s.delay_s.mean()) : "", any && s.detections > 1 ? mc::fmt("%.5f", s.delay_s.stddev()) : "",
                          s.magnitude_at_detection_deg_s.count() ? mc::fmt("%.4E", s.magnitude_at_detection_deg_s.mean()) : "",
                          std::to_string(s.pre_onset_alarms)});
      if (!o.quiet)
        std::fprintf(stderr, "%-14s %-10g %8ld %8.2f [%6.2f, %6.2f] %10s\n",
                     e.sweep_parameter.empty() ? "-" : mc::fmt("%g", values[j]).c_str(), e.taus_deg_s[k], s.runs,
                     100.0 * s.rate(), 100.0 * s.cp.low, 100.0 * s.cp.high, any ? mc::fmt("%.4f", s.delay_s.mean()).c_str() : "");
    }
  }
  write_output(o.out, out.to_string());
  return kExitOk;
}

int cmd_reliability(const Options& o) {
  // sec. 4.7: R = exp(-lambda t) per sensor; the cluster works while at most 4 of 12 failed
  const int points = 201;
  const double max_lt = 3.0;
  mc::CsvTable t;
  t.header = {"lambda_t", "r_sensor", "r4", "r5", "r5aux", "r_cluster", "r5cl"};
  for (int i = 0; i < points; ++i) {
    const double lt = max_lt * i / (points - 1);
    const double r = std::exp(-lt);
    t.rows.push_back({mc::fmt("%.4f", lt), mc::fmt("%.8f", r), mc::fmt("%.8f", reliability_r4(r)), mc::fmt("%.8f", reliability_r5(r)),
                      mc::fmt("%.8f", reliability_r5aux(r)), mc::fmt("%.8f", reliability_cluster(r)), mc::fmt("%.8f", reliability_r5cl(r))});
  }
  write_output(o.out, t.to_string());
  if (!o.quiet)
    std::fprintf(stderr, "reliability curves of sec. 4.7 (eq. 4.4-4.8) for lambda t in [0, %.1f], %d points; R5 = R5aux\n", max_lt, points);
  return kExitOk;
}

int cmd_interval(long k, long n) {
  if (k > n) throw UsageError("K expects a whole number between 0 and " + std::to_string(n) + ", got '" + std::to_string(k) + "'");
  const Interval ci = clopper_pearson(k, n);
  std::printf("%ld of %ld = %.2f %% [%.2f, %.2f]\n", k, n, 100.0 * static_cast<double>(k) / static_cast<double>(n),
              100.0 * ci.low, 100.0 * ci.high);
  return kExitOk;
}

int cmd_validate(const Options& o) {
  if (o.positional.empty()) throw UsageError("validate needs at least one FILE");
  for (const auto& f : o.positional) {
    const auto kind = config::validate_file(f);
    std::printf("%s: valid %s file\n", f.c_str(), config::to_string(kind));
  }
  return kExitOk;
}

}  // namespace fdi::mc
