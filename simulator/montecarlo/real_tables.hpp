#pragma once
// The tables of the real-data Monte Carlo (real_runner.hpp): Markdown for stdout, CSV for
// --out and --calibration-out. Every rate carries its 95 % Clopper-Pearson interval.
#include <string>
#include <vector>

#include "csv.hpp"
#include "experiment_config.hpp"
#include "real_runner.hpp"

namespace fdi::mc {

/// Delays of the correct isolations: mean, median (the middle two averaged when even), p95
/// (nearest rank: the ceil(0.95 n)-th smallest) and max; all NaN when there is none.
struct DelayStats {
  long n = 0;
  double mean = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
};
DelayStats delay_stats(const std::vector<double>& sorted_s);

/// "12.3 s" (for messages).
std::string fmt_seconds(double s);

/// Isolation protocol: one row per swept value.
CsvTable real_isolation_csv(const config::ExperimentConfig& e, const RealResult& r);
std::string real_isolation_markdown(const config::ExperimentConfig& e, const RealResult& r, const RealRunSettings& s);

/// False-alarm protocol: one row per recording, then a total row (recording "total").
CsvTable real_false_alarm_csv(const config::ExperimentConfig& e, const RealResult& r);
std::string real_false_alarm_markdown(const config::ExperimentConfig& e, const RealResult& r, const RealRunSettings& s);

/// The strategy's calibration report of each fault-free replay, one row per entry.
CsvTable real_calibration_csv(const config::ExperimentConfig& e, const RealResult& r);

/// Experiments with `retime:`: what was drawn, the bad samples each unit's retimer rejected
/// and the grid epochs it was absent (summed over the distinct re-timed replays), and the
/// recordings' own bad samples.
std::string real_retime_markdown(const config::ExperimentConfig& e, const RealResult& r);

/// "Elapsed ... real-time factor ..." (not part of the tables: it depends on the machine).
std::string real_timing(const RealResult& r);

}  // namespace fdi::mc
