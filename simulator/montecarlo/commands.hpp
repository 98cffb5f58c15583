#pragma once
// The fdi-montecarlo commands, behind the command line that main.cpp parses (CLI11).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/app.hpp"

namespace fdi::mc {

/// What the command line gave; each command reads the fields its subcommand takes.
struct Options {
  std::string table_id;                 // reproduce
  std::vector<std::string> positional;  // experiment or config files
  long runs = 300;
  bool runs_given = false;
  std::uint64_t seed = 1;
  bool seed_given = false;
  int threads = 0;  // 0: all cores
  std::string out, plot, out_dir, configs, group, config, trajectory;
  std::string calibration_out;  // run, real-data experiments: the strategy's calibration reports
  bool check = false;
  bool quiet = false;
};

/// Arguments that parse but cannot be run (an unknown table, 'all' with --out): exit 2, like
/// a parse error (fdi::run_main prints it with the hint to --help).
using UsageError = fdi::UsageError;

int cmd_list();
int cmd_reproduce(const Options& o);
int cmd_run(const Options& o);
int cmd_compare(const Options& o);
int cmd_validate(const Options& o);
int cmd_reliability(const Options& o);
int cmd_interval(long k, long n);

}  // namespace fdi::mc
