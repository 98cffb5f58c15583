// fdi-montecarlo: reproduces the thesis's tables and runs Monte Carlo experiments from YAML.
// This file is the command line (fdi::cli); the commands are in commands.cpp.
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "attitude_study.hpp"
#include "commands.hpp"
#include "fdi/cli.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/model/error.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/cli.hpp"

using namespace fdi;

namespace {

constexpr long kMaxLong = std::numeric_limits<long>::max();

const char* kUsage = R"(fdi-montecarlo - Monte Carlo runs of the redundant-inertial-sensor FDI core

  fdi-montecarlo reproduce <table-id>|all [options]
  fdi-montecarlo run --config FILE [options]
  fdi-montecarlo compare EXPERIMENT [EXPERIMENT...] [--out-dir DIR] [options]
  fdi-montecarlo validate FILE [FILE...]
  fdi-montecarlo list
  fdi-montecarlo reliability [--out FILE]
  fdi-montecarlo interval K N
  fdi-montecarlo attitude FILE [--out-dir DIR] [--figure REC --unit N --axis A --magnitude M --onset S]
  fdi-montecarlo COMMAND --help    (the options of one command)
)";

const char* kReproduce = R"(Re-simulate one thesis table (or all of them) and compare it with the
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
)";

const char* kRun = R"(Run an experiment described in a YAML file (see configs/experiments/):
protocol false_alarm, detection (any fault mode, one swept parameter) or
isolation (the group's isolation plugin; correct/wrong isolation rates).
CSV to --out or stdout, a summary on stderr.
An experiment with recordings: replays real data instead (false_alarm:
each recording once; isolation: --runs fault runs per recording, default
the file's runs_per_recording): Markdown tables on stdout, CSV to --out,
the strategy's calibration report per recording to --calibration-out.
)";

const char* kCompare = R"(Run isolation experiments (each: a strategy's group, a fault mode and a
swept magnitude) on the same seeds and put them side by side: strategy x
fault type x magnitude -> correct %, wrong %, mean delay, with 95 %
Clopper-Pearson intervals, and the fault-type estimate's accuracy. CSV to
--out or stdout (a Markdown table on stderr); with --out-dir DIR,
DIR/compare.csv, DIR/compare.md and two PNGs per fault type (gnuplot):
rates, and mean delays, against the magnitude.
Every file must have the same seed and runs, unless --seed / --runs say.
)";

const char* kValidate = R"(Check config files (sensor_model, group or experiment). Exit 0 when all
are valid, 2 with 'file:line: key '...': message' on the first error.
)";

const char* kAttitude = R"(What a rate fault costs the attitude on real flights (a study file with
`attitude_study:`, see configs/studies/attitude_cost.yaml). Each run replays
a recording with a step on one unit axis and integrates the attitude from
the onset with (a) the faulty unit alone, (b) the plain mean of the units,
(c) the service's recovered rate, (d) the bias-corrected mean with the
faulty unit dropped d s after the onset, each against the same estimator
on the fault-free values. Markdown tables on stdout; with --out-dir the
tables, per-run CSV and two PNGs (gnuplot).
With --figure RECORDING --unit N --axis x|y|z --magnitude M --onset S: one
replayed flight (group and format from the study file) drawn as
real_flight_step.png (rates, detection statistic, isolation, the attitude
errors (a)(b)(c)) and a summary on stdout.
)";

const char* kInterval = R"(Print K of N as a rate with its 95 % Clopper-Pearson interval, the one
every table uses ("6 of 7 = 85.71 % [42.13, 99.64]"), for rates counted
outside the Monte Carlo runs (bench/restart_cycles.sh).
)";

/// The options every Monte Carlo command takes: runs, seed, threads, CSV file, quiet.
void add_run_options(CLI::App& sub, mc::Options& o) {
  sub.add_option("--runs", o.runs, "Monte Carlo runs per row (default 300, as in the thesis;\nrun and compare: the file's)")
      ->type_name("N")->transform(cli::whole_number(1, 10000000));
  sub.add_option("--seed", o.seed, "master seed (default 1; run and compare: the file's). Run r of\n"
                                   "every row uses a stream derived from (S, r) only: same seed,\n"
                                   "same numbers, whatever the thread count")
      ->type_name("S")->transform(cli::whole_number(0, kMaxLong));
  sub.add_option("--threads", o.threads, "worker threads (default: all cores)")->type_name("N")->transform(cli::whole_number(1, 1024));
  sub.add_option("--out", o.out, "write the CSV here instead of stdout")->type_name("FILE");
  sub.add_flag("--quiet", o.quiet, "no comparison table or summary on stderr");
}

int dispatch(const CLI::App& app, mc::Options& o, long k, long n) {
  if (app.get_subcommands().empty())
    throw mc::UsageError("no command given (reproduce, run, compare, validate, list, reliability, interval)");
  if (app.got_subcommand("list")) return mc::cmd_list();
  if (app.got_subcommand("reproduce")) return mc::cmd_reproduce(o);
  if (app.got_subcommand("run")) return mc::cmd_run(o);
  if (app.got_subcommand("compare")) return mc::cmd_compare(o);
  if (app.got_subcommand("validate")) return mc::cmd_validate(o);
  if (app.got_subcommand("reliability")) return mc::cmd_reliability(o);
  return mc::cmd_interval(k, n);
}

}  // namespace

int main(int argc, char** argv) {
  // 'fdi-montecarlo help [COMMAND]' as 'fdi-montecarlo [COMMAND] --help'
  std::vector<char*> args(argv, argv + argc);
  char help_flag[] = "--help";
  if (argc > 1 && std::strcmp(argv[1], "help") == 0) {
    args.erase(args.begin() + 1);
    args.push_back(help_flag);
  }
  mc::Options o;
  long k = 0, n = 0;
  CLI::App app(kUsage, "fdi-montecarlo");
  fdi::cli::conventions(app);
  app.require_subcommand(0, 1);  // none: a usage error below that names the commands
  app.get_formatter()->column_width(26);

  CLI::App* reproduce = app.add_subcommand("reproduce", kReproduce);
  reproduce->add_option("table-id", o.table_id, "a table id of 'list', or all")->required();
  add_run_options(*reproduce, o);
  reproduce->add_option("--plot", o.plot, "draw ours with its interval band over the thesis's points as\na PNG (needs gnuplot)")
      ->type_name("FILE");
  reproduce->add_option("--out-dir", o.out_dir, "(all) write table_<id>.csv and table_<id>.png per table in DIR")
      ->type_name("DIR");
  reproduce->add_flag("--check", o.check, "exit 1 if any row disagrees with the thesis and no known\nthesis anomaly explains it");
  reproduce->add_option("--configs", o.configs, "where configs/groups/*.yaml live (default: $FDI_CONFIG_DIR,\n"
                                                "then share/fdi/configs beside this executable's bin/:\n"
                                                "the install prefix's, or the build tree's)")
      ->type_name("DIR");
  reproduce->add_option("--group", o.group, "use this group file instead of the table's default")->type_name("FILE");
  reproduce->add_option("--trajectory", o.trajectory, "true rate for the fault tables: zero (the default, which\n"
                                                      "fits them better: docs/reproduction.md) or thesis_eq_4_1;\n"
                                                      "the false-alarm tables always use zero, as the thesis states")
      ->type_name("zero|thesis_eq_4_1")->check(CLI::IsMember({"zero", "thesis_eq_4_1"}).description(""));

  CLI::App* run = app.add_subcommand("run", kRun);
  run->add_option("--config", o.config, "the experiment file")->type_name("FILE")->required();
  add_run_options(*run, o);
  run->add_option("--calibration-out", o.calibration_out,
                  "real-data experiments: write each recording's calibration report\n(end of the strategy's calibration, fault-free replay) as CSV")
      ->type_name("FILE");

  CLI::App* compare = app.add_subcommand("compare", kCompare);
  compare->add_option("EXPERIMENT", o.positional, "isolation experiment files")->required();
  add_run_options(*compare, o);
  compare->add_option("--out-dir", o.out_dir, "write compare.csv, compare.md and compare_<fault>.png here")->type_name("DIR");

  CLI::App* validate = app.add_subcommand("validate", kValidate);
  validate->add_option("FILE", o.positional, "config files")->required();

  app.add_subcommand("list", "List the reproducible tables and their protocols.\n");

  CLI::App* reliability = app.add_subcommand(
      "reliability", "Write the reliability curves of sec. 4.7 (R4, R5, R5aux, R5cl, eq. 4.4-4.8)\nagainst lambda*t as CSV.\n");
  reliability->add_option("--out", o.out, "write the CSV here instead of stdout")->type_name("FILE");
  reliability->add_flag("--quiet", o.quiet, "no summary on stderr");

  mc::AttitudeOptions ao;
  CLI::App* attitude = app.add_subcommand("attitude", kAttitude);
  attitude->add_option("FILE", ao.file, "the study file (attitude_study:)")->required();
  attitude->add_option("--out-dir", ao.out_dir, "write <name>.md, <name>_runs.csv, <name>_drop.csv and the PNGs here")
      ->type_name("DIR");
  attitude->add_option("--figures-dir", ao.figures_dir, "the PNGs here instead of --out-dir")->type_name("DIR");
  attitude->add_option("--threads", ao.threads, "worker threads (default: all cores)")->type_name("N")
      ->transform(cli::whole_number(1, 1024));
  attitude->add_flag("--quiet", ao.quiet, "no progress on stderr");
  CLI::Option* fig = attitude->add_option("--figure", ao.figure, "draw one replayed flight instead: real_flight_step.png")
                         ->type_name("RECORDING");
  attitude->add_option("--unit", ao.unit, "--figure: the faulty unit, 1..N")->type_name("N")
      ->transform(cli::whole_number(1, 64))->needs(fig);
  attitude->add_option("--axis", ao.axis, "--figure: its faulty axis")->type_name("x|y|z")
      ->check(CLI::IsMember({"x", "y", "z"}).description(""))->needs(fig);
  attitude->add_option("--magnitude", ao.magnitude_deg_s, "--figure: the step (deg/s)")->type_name("M")->needs(fig);
  attitude->add_option("--onset", ao.onset_s, "--figure: the step's onset (s from the start)")->type_name("S")->needs(fig);

  CLI::App* interval = app.add_subcommand("interval", kInterval);
  interval->add_option("K", k, "successes")->required()->transform(cli::whole_number(0, kMaxLong));
  interval->add_option("N", n, "trials")->required()->transform(cli::whole_number(1, kMaxLong));

  if (int rc = fdi::cli::parse(app, static_cast<int>(args.size()), args.data()); rc >= 0) return rc;
  for (const CLI::App* sub : {reproduce, run, compare}) {
    if (sub->count("--runs")) o.runs_given = true;
    if (sub->count("--seed")) o.seed_given = true;
  }
  if (o.threads == 0) o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return fdi::run_main<config::ConfigError, PluginError, ModelError>("fdi-montecarlo", [&] {
    if (app.got_subcommand("attitude")) return mc::cmd_attitude(ao);
    return dispatch(app, o, k, n);
  });
}
