#pragma once
// `fdi-montecarlo compare`: isolation experiments (each a strategy's group, one fault mode and
// one swept parameter) run on the same seeds, side by side: one table strategy x fault type x
// magnitude -> correct %, wrong %, mean delay, with 95 % Clopper-Pearson intervals, and one
// PNG per fault type of the rates against the magnitude (like the thesis's figs. 4.14-4.21).
#include <string>
#include <vector>

#include "csv.hpp"
#include "experiment_config.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "runner.hpp"

namespace fdi::mc {

/// One swept value of one isolation experiment.
struct CompareRow {
  std::string experiment, strategy, group, fault_type, swept_parameter;
  int channel = 0;          // 1-based, as in the config (mains first, then helpers)
  bool helper_fault = false;
  double value = 0.0;       // the swept value (NaN when nothing is swept)
  IsolationSummary summary;
};

/// Runs every swept value of an isolation experiment with `runs` runs from `seed`.
std::vector<CompareRow> run_isolation_rows(const config::ExperimentConfig& e, long runs, std::uint64_t seed, int threads,
                                           const ProgressFn& progress = {});

/// The counts and rates of an isolation summary as CSV cells, for `run` and `compare` alike:
/// n_runs, correct, its %, its 95 % Clopper-Pearson bounds (%), wrong, its %, its bounds.
std::vector<std::string> rate_cells(const IsolationSummary& s);

/// The comparison as CSV (one row per CompareRow) and as a Markdown table.
CsvTable compare_csv(const std::vector<CompareRow>& rows);
std::string compare_markdown(const std::vector<CompareRow>& rows, long runs, std::uint64_t seed);

/// Two PNGs per fault type (and helper/main target) in dir: compare_<type>[_helper].png with
/// the correct % of every experiment (solid) and its wrong % (dashed) against the swept
/// value, log x, and compare_<type>[_helper]_delay.png with the mean delay of the correct
/// isolations, log-log. Returns the files written. Throws when gnuplot fails.
std::vector<std::string> plot_compare(const std::vector<CompareRow>& rows, const std::string& dir);

}  // namespace fdi::mc
