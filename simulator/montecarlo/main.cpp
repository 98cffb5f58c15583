// fdi-montecarlo: reproduces the thesis's tables and runs Monte Carlo experiments from YAML.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "experiment_config.hpp"
#include "validate_config.hpp"
#include "fdi/model/error.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/simulation/statistics.hpp"
#include "runner.hpp"
#include "compare.hpp"
#include "tables.hpp"

namespace fs = std::filesystem;
using namespace fdi;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // run-time failure, or --check found a mismatch
constexpr int kExitUsage = 2;    // bad command line or bad configuration

const char* kHelp = R"(fdi-montecarlo - Monte Carlo runs of the redundant-inertial-sensor FDI core

Usage:
  fdi-montecarlo reproduce <table-id>|all [options]
  fdi-montecarlo run --config FILE [options]
  fdi-montecarlo compare EXPERIMENT [EXPERIMENT...] [--out-dir DIR] [options]
  fdi-montecarlo validate FILE [FILE...]
  fdi-montecarlo list
  fdi-montecarlo reliability [--out FILE]
  fdi-montecarlo interval K N
  fdi-montecarlo --help

Commands:
  reproduce   Re-simulate one thesis table (or all of them) and compare it with the
              thesis row by row. Writes CSV with the thesis's own column names (our
              values, our 95 % Clopper-Pearson bounds in cp_low_pct/cp_high_pct) to
              --out or stdout, and a side-by-side comparison on stderr: ours against
              the thesis with both intervals, flagging rows whose intervals do not
              overlap (NO-OVERLAP), whose wrong-isolation rates do not (WRONG) or
              whose mean delay disagrees (DELAY) beyond max(0.01 s, 20 %, 3 standard
              errors of the thesis mean).
              Detection tables 4.1 4.2 A.1-A.8 A.36-A.43; isolation tables 4.3-4.9
              and A.9-A.35, run through the isolation plugins (see 'list'). The
              5-main tables 4.5-4.9 apply the helper-tie rule to sensor 5, as the
              thesis's own runs did (docs/isolation.md); a --group file with
              'helper_tie_channel: 0' in its isolation settings runs the text's rule.
  run         Run an experiment described in a YAML file (see configs/experiments/):
              protocol false_alarm, detection (any fault mode, one swept parameter) or
              isolation (the group's isolation plugin; correct/wrong isolation rates).
              CSV to --out or stdout, a summary on stderr.
  compare     Run isolation experiments (each: a strategy's group, a fault mode and a
              swept magnitude) on the same seeds and put them side by side: strategy x
              fault type x magnitude -> correct %, wrong %, mean delay, with 95 %
              Clopper-Pearson intervals, and the fault-type estimate's accuracy. CSV to
              --out or stdout (a Markdown table on stderr); with --out-dir DIR,
              DIR/compare.csv, DIR/compare.md and two PNGs per fault type (gnuplot):
              rates, and mean delays, against the magnitude.
              Every file must have the same seed and runs, unless --seed / --runs say.
  validate    Check config files (sensor_model, group or experiment). Exit 0 when all
              are valid, 2 with 'file:line: key '...': message' on the first error.
  list        List the reproducible tables and their protocols.
  reliability Write the reliability curves of sec. 4.7 (R4, R5, R5aux, R5cl, eq. 4.4-4.8)
              against lambda*t as CSV.
  interval    Print K of N as a rate with its 95 % Clopper-Pearson interval, the one
              every table uses ("6 of 7 = 85.71 % [42.13, 99.64]"), for rates counted
              outside the Monte Carlo runs (bench/restart_cycles.sh).

Options:
  --runs N       Monte Carlo runs per row (default 300, as in the thesis)
  --seed S       master seed (default 1). Run r of every row uses a stream derived
                 from (S, r) only: same seed, same numbers, whatever the thread count.
  --threads T    worker threads (default: all cores)
  --out FILE     write the CSV here instead of stdout
  --plot FILE    (reproduce) draw ours with its interval band over the thesis's points
                 as a PNG (needs gnuplot)
  --out-dir DIR  (reproduce all) write table_<id>.csv and table_<id>.png per table in DIR;
                 (compare) compare.csv, compare.md and compare_<fault>.png in DIR
  --check        (reproduce) exit 1 if any row disagrees with the thesis and no known
                 thesis anomaly explains it
  --configs DIR  where configs/groups/*.yaml live (default: $FDI_CONFIG_DIR, then the
                 install prefix's share/fdi/configs, then the source tree)
  --group FILE   (reproduce) use this group file instead of the table's default
  --trajectory T (reproduce) true rate for the fault tables: zero (the default, which
                 fits them better: docs/reproduction.md) or thesis_eq_4_1; the
                 false-alarm tables always use zero, as the thesis states
  --config FILE  (run) the experiment file
  --quiet        no comparison table or summary on stderr

Exit status: 0 success, 1 run-time failure or --check mismatch, 2 usage or config error.
)";

struct Options {
  std::string command;
  std::vector<std::string> positional;
  long runs = 300;
  bool runs_given = false;
  std::uint64_t seed = 1;
  bool seed_given = false;
  int threads = 0;
  std::string out, plot, out_dir, configs, group, config, trajectory;
  bool check = false;
  bool quiet = false;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "fdi-montecarlo: %s\nTry 'fdi-montecarlo --help'.\n", msg.c_str());
  std::exit(kExitUsage);
}

long parse_long(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || x < lo || x > hi)
    usage_error(flag + " expects a whole number between " + std::to_string(lo) + " and " + std::to_string(hi) +
                ", got '" + v + "'");
  return static_cast<long>(x);
}

Options parse_args(int argc, char** argv) {
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) usage_error("no command given");
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) usage_error(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h" || a == "help") {
      std::fputs(kHelp, stdout);
      std::exit(kExitOk);
    } else if (a == "--runs") {
      o.runs = parse_long(a, value(), 1, 10000000);
      o.runs_given = true;
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(parse_long(a, value(), 0, std::numeric_limits<long>::max()));
      o.seed_given = true;
    } else if (a == "--threads") {
      o.threads = static_cast<int>(parse_long(a, value(), 1, 1024));
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--plot") {
      o.plot = value();
    } else if (a == "--out-dir") {
      o.out_dir = value();
    } else if (a == "--configs") {
      o.configs = value();
    } else if (a == "--group") {
      o.group = value();
    } else if (a == "--trajectory") {
      o.trajectory = value();
      if (o.trajectory != "zero" && o.trajectory != "thesis_eq_4_1")
        usage_error("--trajectory expects zero or thesis_eq_4_1, got '" + o.trajectory + "'");
    } else if (a == "--config") {
      o.config = value();
    } else if (a == "--check") {
      o.check = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a.size() > 1 && a[0] == '-') {
      usage_error("unknown option '" + a + "'");
    } else if (o.command.empty()) {
      o.command = a;
    } else {
      o.positional.push_back(a);
    }
  }
  if (o.threads == 0) o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return o;
}

std::string exe_dir() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::string find_configs_dir(const Options& o) {
  std::vector<std::string> candidates;
  if (!o.configs.empty()) candidates.push_back(o.configs);
  if (const char* env = std::getenv("FDI_CONFIG_DIR")) candidates.emplace_back(env);
  candidates.push_back(exe_dir() + "/../share/fdi/configs");
  candidates.emplace_back(FDI_SOURCE_CONFIG_DIR);
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(fs::path(c) / "groups", ec)) return c;
  }
  usage_error("cannot find the configs directory (looked in --configs, $FDI_CONFIG_DIR, the install prefix and " +
              std::string(FDI_SOURCE_CONFIG_DIR) + ")");
}

void write_output(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    return;
  }
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

std::string file_id(const std::string& id) {
  std::string s = id;
  for (auto& ch : s)
    if (ch == '.') ch = '_';
  return s;
}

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
  if (o.positional.size() != 1) usage_error("reproduce takes one table id (or 'all'); see 'fdi-montecarlo list'");
  const std::string id = o.positional[0];
  std::vector<const mc::TableSpec*> specs;
  if (id == "all") {
    if (!o.out.empty() || !o.plot.empty()) usage_error("reproduce all writes one file per table: use --out-dir DIR");
    for (const auto& s : mc::table_specs()) specs.push_back(&s);
  } else {
    const mc::TableSpec* s = mc::find_table(id);
    if (!s) usage_error("unknown table '" + id + "'; reproducible tables: see 'fdi-montecarlo list'");
    specs.push_back(s);
  }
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

int cmd_compare(const Options& o) {
  if (o.positional.empty()) usage_error("compare needs at least one isolation experiment FILE");
  std::vector<config::ExperimentConfig> exps;
  for (const auto& f : o.positional) {
    exps.push_back(config::load_experiment(f));
    if (exps.back().protocol != config::Protocol::isolation)
      usage_error("compare runs isolation experiments; " + f + " has another protocol");
  }
  // the same seeds for every strategy: the first file's (or --seed / --runs), and a file that
  // says otherwise is an error rather than a silent override
  const std::uint64_t seed = o.seed_given ? o.seed : exps.front().seed;
  const long runs = o.runs_given ? o.runs : exps.front().runs;
  for (std::size_t i = 1; i < exps.size(); ++i) {
    if (!o.seed_given && exps[i].seed != seed)
      usage_error(o.positional[i] + " has seed " + std::to_string(exps[i].seed) + ", " + o.positional[0] + " " +
                  std::to_string(seed) + ": compare runs every strategy on the same seeds (give --seed to override)");
    if (!o.runs_given && exps[i].runs != runs)
      usage_error(o.positional[i] + " has " + std::to_string(exps[i].runs) + " runs, " + o.positional[0] + " " +
                  std::to_string(runs) + " (give --runs to override)");
  }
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
  if (o.config.empty()) usage_error("run needs --config FILE");
  config::ExperimentConfig e = config::load_experiment(o.config);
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

int cmd_interval(const Options& o) {
  if (o.positional.size() != 2) usage_error("interval takes K and N (K successes in N trials)");
  const long n = parse_long("N", o.positional[1], 1, std::numeric_limits<long>::max());
  const long k = parse_long("K", o.positional[0], 0, n);
  const Interval ci = clopper_pearson(k, n);
  std::printf("%ld of %ld = %.2f %% [%.2f, %.2f]\n", k, n, 100.0 * static_cast<double>(k) / static_cast<double>(n),
              100.0 * ci.low, 100.0 * ci.high);
  return kExitOk;
}

int cmd_validate(const Options& o) {
  if (o.positional.empty()) usage_error("validate needs at least one FILE");
  for (const auto& f : o.positional) {
    const auto kind = config::validate_file(f);
    std::printf("%s: valid %s file\n", f.c_str(), config::to_string(kind));
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_args(argc, argv);
  try {
    if (o.command == "reproduce") return cmd_reproduce(o);
    if (o.command == "run") return cmd_run(o);
    if (o.command == "compare") return cmd_compare(o);
    if (o.command == "validate") return cmd_validate(o);
    if (o.command == "list") return cmd_list();
    if (o.command == "reliability") return cmd_reliability(o);
    if (o.command == "interval") return cmd_interval(o);
    usage_error(o.command.empty() ? "no command given" : "unknown command '" + o.command + "'");
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const PluginError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const ModelError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fdi-montecarlo: %s\n", e.what());
    return kExitFailure;
  }
}
