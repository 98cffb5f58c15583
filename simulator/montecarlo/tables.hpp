#pragma once
// Reproduction of the thesis's detection tables: each table's rows give the parameters,
// the simulation gives the values, and both are compared row by row.
#include <cstdint>
#include <string>
#include <vector>

#include "csv.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "runner.hpp"

namespace fdi::mc {

enum class TableKind { false_alarm, step_detection, ramp_detection, wrong_isolation, step_isolation, ramp_isolation };
inline bool is_isolation(TableKind k) { return k == TableKind::wrong_isolation || k == TableKind::step_isolation || k == TableKind::ramp_isolation; }

struct TableSpec {
  std::string id;        // "4.1", "A.36", ...
  std::string file;      // embedded CSV name
  TableKind kind;
  std::string group;     // configs/groups/<group>.yaml: four_main, five_main, aux_sensor, knn_cluster, five_principal
  double duration_s;     // digest sec. 8: 600 s FA, 60 s SD, 120 s RD
  double onset_s;        // 20 s for SD/RD
  Trajectory::Kind trajectory;
  /// Added to our mean delay before comparing with this table's delays: the thesis's own
  /// convention differs by whole samples in some tables (see docs/reproduction.md).
  double thesis_delay_offset_s = 0.0;
  /// five_principal tables: the channel (1-based) the thesis's runs applied the helper-tie
  /// rule to (sensor 5; docs/isolation.md), unless the group file sets helper_tie_channel.
  int helper_tie_channel = 0;
};

const std::vector<TableSpec>& table_specs();
const TableSpec* find_table(const std::string& id);
/// The thesis CSV of a table, as embedded in the executable.
CsvTable thesis_table(const TableSpec& spec);

/// A row of the thesis that is known to be inconsistent in the thesis itself.
struct ThesisAnomaly {
  std::string table_id;
  double key_value;  // tau (FA) or magnitude / slope
  std::string note;
};
const std::vector<ThesisAnomaly>& thesis_anomalies();

struct RowComparison {
  std::string label;  // "tau=4e-05" or "mag=1e-04"
  bool has_rate = false;
  double ours_pct = 0, ours_lo = 0, ours_hi = 0;
  double thesis_pct = 0, thesis_lo = 0, thesis_hi = 0;
  bool rate_ok = true;
  bool has_delay = false;
  double ours_delay_s = 0, thesis_delay_s = 0, delay_tol_s = 0;  // ours_delay_s includes the table's offset
  bool delay_ok = true;
  // Step and ramp isolation tables: the wrong-isolation rate too (the thesis prints it
  // without an interval; its interval is that of the printed rate over 300 runs).
  bool has_wrong = false;
  double ours_wrong_pct = 0, ours_wrong_lo = 0, ours_wrong_hi = 0;
  double thesis_wrong_pct = 0, thesis_wrong_lo = 0, thesis_wrong_hi = 0;
  bool wrong_ok = true;
  std::string anomaly;  // non-empty: a known thesis inconsistency explains a flag here
  bool ok() const { return rate_ok && delay_ok && wrong_ok; }
};

struct Reproduction {
  TableSpec spec;
  long runs = 0;
  std::uint64_t seed = 0;
  CsvTable thesis;
  CsvTable ours;  // same columns as the thesis CSV
  std::vector<RowComparison> rows;
  std::vector<DetectionSummary> summaries;  // one per row (detection tables)
  std::vector<IsolationSummary> isolation_summaries;  // one per row (isolation tables)
  long unexplained_mismatches() const;
};

/// Runs the simulation for every row of the table.
Reproduction reproduce_table(const TableSpec& spec, const GroupModel& group, long runs, std::uint64_t seed,
                             int threads, const ProgressFn& progress = {});

/// Intervals [a, b] and [c, d] in percent overlap (0.005 pct slack for the thesis's rounding).
bool intervals_overlap(double a, double b, double c, double d);
/// Delay agreement: |ours - thesis| <= max(0.01 s, 20 %, 3 standard errors of the thesis mean).
double delay_tolerance_s(double thesis_mean_s, double thesis_std_s, double thesis_detections);

/// Side-by-side table on a FILE (stderr in the CLI).
void print_comparison(const Reproduction& rep, std::FILE* out);

/// Draws ours (line + interval band) over the thesis's points with gnuplot. Throws on failure.
void plot_reproduction(const Reproduction& rep, const std::string& png_path);

}  // namespace fdi::mc
