#include "tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "fdi/plugin_host.hpp"
#include "gnuplot.hpp"

namespace fdi::mc {

// Generated at build time from tests/data/thesis/*.csv (cmake/FdiEmbed.cmake).
namespace embedded {
const std::vector<std::pair<std::string_view, std::string_view>>& embedded_files();
}


const std::vector<TableSpec>& table_specs() {
  using K = TableKind;
  using T = Trajectory::Kind;
  static const std::vector<TableSpec> specs = [] {
    std::vector<TableSpec> s;
    // The thesis states w = 0 for its false-alarm runs and no true rate for its fault runs;
    // w = 0 fits its fault tables better than eq. 4.1 (docs/reproduction.md), so it is used.
    s.push_back({"4.1", "table_4_1_false_alarm_4_sensors.csv", K::false_alarm, "four_main", 600, 0, T::zero, 0.0});
    s.push_back({"4.2", "table_4_2_false_alarm_5_sensors.csv", K::false_alarm, "five_main", 600, 0, T::zero, 0.0});
    const char* sd4[] = {"table_a_01_four_main_step_detection_tau_10e-5.csv", "table_a_02_four_main_step_detection_tau_8e-5.csv",
                         "table_a_03_four_main_step_detection_tau_6e-5.csv", "table_a_04_four_main_step_detection_tau_4e-5.csv"};
    const char* rd4[] = {"table_a_05_four_main_ramp_detection_tau_10e-5.csv", "table_a_06_four_main_ramp_detection_tau_8e-5.csv",
                         "table_a_07_four_main_ramp_detection_tau_6e-5.csv", "table_a_08_four_main_ramp_detection_tau_4e-5.csv"};
    const char* sd5[] = {"table_a_36_five_main_step_detection_tau_8e-5.csv", "table_a_37_five_main_step_detection_tau_6e-5.csv",
                         "table_a_38_five_main_step_detection_tau_4e-5.csv", "table_a_39_five_main_step_detection_tau_3e-5.csv"};
    const char* rd5[] = {"table_a_40_five_main_ramp_detection_tau_8e-5.csv", "table_a_41_five_main_ramp_detection_tau_6e-5.csv",
                         "table_a_42_five_main_ramp_detection_tau_4e-5.csv", "table_a_43_five_main_ramp_detection_tau_3e-5.csv"};
    for (int i = 0; i < 4; ++i) {
      s.push_back({"A." + std::to_string(1 + i), sd4[i], K::step_detection, "four_main", 60, 20, T::zero, 0.0});
    }
    for (int i = 0; i < 4; ++i) {
      s.push_back({"A." + std::to_string(5 + i), rd4[i], K::ramp_detection, "four_main", 120, 20, T::zero, 0.0});
    }
    for (int i = 0; i < 4; ++i) {
      // The 5-main step tables read one sample (0.01 s) later than the 4-main step tables and
      // the 5-main ramp tables wherever detection is immediate (0.04 vs 0.03 s): as if their
      // steps started on the sample after t_f. A ramp is 0 at t_f either way, so only steps shift.
      s.push_back({"A." + std::to_string(36 + i), sd5[i], K::step_detection, "five_main", 60, 20, T::zero, 0.01});
    }
    for (int i = 0; i < 4; ++i) {
      s.push_back({"A." + std::to_string(40 + i), rd5[i], K::ramp_detection, "five_main", 120, 20, T::zero, 0.0});
    }
    // Isolation tables: run length and onset are not stated by the thesis (docs/isolation.md).
    const double si_run = 60, ri_run = 1820, onset = 20;
    s.push_back({"4.3", "table_4_3_aux_wrong_isolation_eps_phi.csv", K::wrong_isolation, "aux_sensor", si_run, onset, T::zero, 0.0});
    s.push_back({"4.4", "table_4_4_aux_wrong_isolation_matrix_long.csv", K::wrong_isolation, "aux_sensor", si_run, onset, T::zero, 0.0});
    s.push_back({"4.5", "table_4_5_five_main_wrong_isolation_matrix_long.csv", K::wrong_isolation, "five_principal", si_run, onset, T::zero, 0.01, 5});
    s.push_back({"4.6", "table_4_6_five_main_step_isolation_eps_0.0005.csv", K::step_isolation, "five_principal", si_run, onset, T::zero, 0.01, 5});
    s.push_back({"4.7", "table_4_7_five_main_step_isolation_eps_0.0001.csv", K::step_isolation, "five_principal", si_run, onset, T::zero, 0.01, 5});
    s.push_back({"4.8", "table_4_8_five_main_ramp_isolation_eps_0.0005.csv", K::ramp_isolation, "five_principal", ri_run, onset, T::zero, 0.01, 5});
    s.push_back({"4.9", "table_4_9_five_main_ramp_isolation_eps_0.0001.csv", K::ramp_isolation, "five_principal", ri_run, onset, T::zero, 0.01, 5});
    const char* aux_si[] = {"0.0125", "0.0100", "0.0075", "0.0050", "0.0025"};
    for (int i = 0; i < 5; ++i)
      s.push_back({"A." + std::to_string(9 + i), std::string("table_a_") + (9 + i < 10 ? "0" : "") + std::to_string(9 + i) +
                   "_aux_step_isolation_eps_" + aux_si[i] + ".csv", K::step_isolation, "aux_sensor", si_run, onset, T::zero, 0.0});
    const char* aux_ri[] = {"0.0125", "0.0100", "0.0075", "0.0050", "0.0025", "0.0020"};
    for (int i = 0; i < 6; ++i)
      s.push_back({"A." + std::to_string(14 + i), "table_a_" + std::to_string(14 + i) + "_aux_ramp_isolation_eps_" + aux_ri[i] + ".csv",
                   K::ramp_isolation, "aux_sensor", ri_run, onset, T::zero, 0.0});
    const char* cl_wi[] = {"0.0025", "0.0050", "0.0075", "0.0100"};
    for (int i = 0; i < 4; ++i)
      s.push_back({"A." + std::to_string(20 + i), "table_a_" + std::to_string(20 + i) + "_cluster_wrong_isolation_eps_" + cl_wi[i] + ".csv",
                   K::wrong_isolation, "knn_cluster", si_run, onset, T::zero, 0.0});
    const char* cl_phi[] = {"0.0200", "0.0500", "0.1000", "0.1500", "0.2000", "0.2500"};
    for (int i = 0; i < 6; ++i)
      s.push_back({"A." + std::to_string(24 + i), "table_a_" + std::to_string(24 + i) + "_cluster_step_isolation_phi_" + cl_phi[i] + ".csv",
                   K::step_isolation, "knn_cluster", si_run, onset, T::zero, 0.0});
    for (int i = 0; i < 6; ++i)
      s.push_back({"A." + std::to_string(30 + i), "table_a_" + std::to_string(30 + i) + "_cluster_ramp_isolation_phi_" + cl_phi[i] + ".csv",
                   K::ramp_isolation, "knn_cluster", ri_run, onset, T::zero, 0.0});
    return s;
  }();
  return specs;
}

const TableSpec* find_table(const std::string& id) {
  for (const auto& s : table_specs())
    if (s.id == id) return &s;
  return nullptr;
}

CsvTable thesis_table(const TableSpec& spec) {
  for (const auto& [name, text] : embedded::embedded_files())
    if (name == spec.file) return parse_csv(text);
  throw std::runtime_error("thesis table " + spec.file + " is not embedded in this build");
}

const std::vector<ThesisAnomaly>& thesis_anomalies() {
  static const std::vector<ThesisAnomaly> a = {
      {"A.1", 6.5e-5, "thesis prints 15.53 %, not a multiple of 1/300; its CP (11.45; 19.92) is that of 46/300 = 15.33 %"},
  };
  return a;
}

bool intervals_overlap(double a, double b, double c, double d) {
  constexpr double kSlack = 0.005;  // thesis intervals are rounded to 0.01 %
  return a <= d + kSlack && c <= b + kSlack;
}

double delay_tolerance_s(double mean_s, double std_s, double detections) {
  double tol = std::max(0.01, 0.2 * std::abs(mean_s));
  if (detections > 0 && std::isfinite(std_s)) tol = std::max(tol, 3.0 * std_s / std::sqrt(detections));
  return tol + 1e-9;  // delays are whole samples; absorb their binary rounding
}

long Reproduction::unexplained_mismatches() const {
  long n = 0;
  for (const auto& r : rows)
    if (!r.ok() && r.anomaly.empty()) ++n;
  return n;
}

namespace {

void set_param(GroupModel& g, const std::string& key, const std::string& value) {
  if (!value.empty()) g.isolation.set(key, value);
}

/// The 95 % Clopper-Pearson interval of a rate the thesis prints without one (300 runs).
Interval printed_rate_interval(double pct) { return clopper_pearson(std::lround(pct * 3.0), 300); }

/// A reproduction with the thesis table loaded and nothing run yet.
Reproduction start_reproduction(const TableSpec& spec, long runs, std::uint64_t seed) {
  Reproduction rep;
  rep.spec = spec;
  rep.runs = runs;
  rep.seed = seed;
  rep.thesis = thesis_table(spec);
  rep.ours.header = rep.thesis.header;
  return rep;
}

Reproduction reproduce_isolation(const TableSpec& spec, const GroupModel& base, long runs, std::uint64_t seed,
                                 int threads, const ProgressFn& progress) {
  Reproduction rep = start_reproduction(spec, runs, seed);
  const CsvTable& th = rep.thesis;
  const bool wi = spec.kind == TableKind::wrong_isolation;
  const bool ramp = spec.kind == TableKind::ramp_isolation;
  const char* rate_col = wi ? "wrong_isolation_pct" : "correct_isolation_pct";
  std::vector<IsolationTrial> trials;
  std::vector<StrategyFactory> factories;
  std::vector<bool> skip(th.rows.size(), false);
  for (std::size_t r = 0; r < th.rows.size(); ++r) {
    GroupModel g = base;
    auto opt = [&](const char* col) { return th.col(col) >= 0 ? th.cell(r, col) : std::string(); };
    set_param(g, "kappa", opt("kappa"));
    set_param(g, "eps_deg_s", opt("eps_deg_s"));
    set_param(g, "phi_deg_s", opt("phi_deg_s"));
    set_param(g, "k_neighbors", opt("k_neighbors"));
    set_param(g, "rho_deg_s", opt("rho_deg_s"));
    if (!opt("tau_deg_s").empty()) g.tau_deg_s = parse_number(opt("tau_deg_s"));
    // a group file's own helper_tie_channel (0 = none) wins
    if (spec.helper_tie_channel > 0 && g.isolation.plugin == "five_principal" && !g.isolation.find("helper_tie_channel"))
      set_param(g, "helper_tie_channel", std::to_string(spec.helper_tie_channel));
    // matrix tables print NA (empty) for the cells they did not run (eps > phi)
    if (th.cell(r, rate_col).empty()) skip[r] = true;
    IsolationTrial t;
    t.group = g;
    t.trajectory.kind = spec.trajectory;
    t.duration_s = spec.duration_s;
    t.fault.type = ramp ? FaultType::ramp : FaultType::step;
    t.fault.channel = 0;
    t.fault.onset_s = spec.onset_s;
    // wrong-isolation tables use the smallest always-detected step, 4e-5 deg/s (sec. 4.3.1)
    const std::string mag = opt("fault_magnitude_deg_s");
    t.fault.magnitude_deg_s = mag.empty() ? 4e-5 : parse_number(mag);
    if (ramp) t.fault.slope_deg_s2 = parse_number(th.cell(r, "ramp_slope_deg_s2"));
    trials.push_back(t);
  }
  // Rows not run get one dummy run each; their outputs stay empty.
  std::vector<IsolationTrial> to_run;
  std::vector<std::size_t> index(trials.size(), 0);
  for (std::size_t r = 0; r < trials.size(); ++r) {
    if (skip[r]) continue;
    index[r] = to_run.size();
    to_run.push_back(trials[r]);
    factories.push_back(make_strategy_factory(trials[r].group));
  }
  const auto outcomes = run_isolation_trials(to_run, factories, runs, seed, threads, progress);
  auto fmt_delay = [&](double v) { return fmt(ramp ? "%.3E" : "%.5f", v); };
  for (std::size_t r = 0; r < th.rows.size(); ++r) {
    std::vector<std::string> row = th.rows[r];
    auto set = [&](const char* name, const std::string& v) {
      const int c = th.col(name);
      if (c >= 0) row[static_cast<std::size_t>(c)] = v;
    };
    RowComparison cmp;
    const std::string key = ramp ? th.cell(r, "ramp_slope_deg_s2")
                            : wi ? "eps=" + th.cell(r, "eps_deg_s") + ",phi=" + th.cell(r, "phi_deg_s")
                                 : th.cell(r, "fault_magnitude_deg_s");
    cmp.label = (ramp ? "slope=" : wi ? "" : "step=") + key;
    IsolationSummary s;
    if (!skip[r]) {
      s = summarize_isolation(to_run[index[r]], outcomes[index[r]]);
      set("n_runs", std::to_string(runs));
      const double ours_pct = 100.0 * static_cast<double>(wi ? s.wrong : s.correct) / static_cast<double>(s.runs);
      const Interval ci = wi ? s.cp_wrong : s.cp_correct;
      set(rate_col, fmt("%.2f", ours_pct));
      if (!wi) {
        set("wrong_isolation_pct", fmt("%.2f", 100.0 * static_cast<double>(s.wrong) / static_cast<double>(s.runs)));
        const std::string tw = th.col("wrong_isolation_pct") >= 0 ? th.cell(r, "wrong_isolation_pct") : "";
        if (!tw.empty()) {
          cmp.has_wrong = true;
          cmp.ours_wrong_pct = 100.0 * static_cast<double>(s.wrong) / static_cast<double>(s.runs);
          cmp.ours_wrong_lo = 100.0 * s.cp_wrong.low;
          cmp.ours_wrong_hi = 100.0 * s.cp_wrong.high;
          cmp.thesis_wrong_pct = parse_number(tw);
          const Interval t = printed_rate_interval(cmp.thesis_wrong_pct);
          cmp.thesis_wrong_lo = 100.0 * t.low;
          cmp.thesis_wrong_hi = 100.0 * t.high;
          cmp.wrong_ok = intervals_overlap(cmp.ours_wrong_lo, cmp.ours_wrong_hi, cmp.thesis_wrong_lo, cmp.thesis_wrong_hi);
        }
      }
      set("cp_low_pct", fmt("%.2f", 100.0 * ci.low));
      set("cp_high_pct", fmt("%.2f", 100.0 * ci.high));
      const bool any = s.correct > 0;
      set("mean_delay_s", any ? fmt_delay(s.delay_s.mean()) : "");
      set("std_delay_s", s.correct > 1 ? fmt_delay(s.delay_s.stddev()) : "");
      set("magnitude_at_isolation_deg_s", ramp && any ? fmt("%.3E", s.magnitude_at_isolation_deg_s.mean()) : "");
      cmp.has_rate = th.col("cp_low_pct") >= 0 && !th.cell(r, "cp_low_pct").empty();
      cmp.ours_pct = ours_pct;
      cmp.ours_lo = 100.0 * ci.low;
      cmp.ours_hi = 100.0 * ci.high;
      cmp.thesis_pct = parse_number(th.cell(r, rate_col));
      if (cmp.has_rate) {
        cmp.thesis_lo = parse_number(th.cell(r, "cp_low_pct"));
        cmp.thesis_hi = parse_number(th.cell(r, "cp_high_pct"));
        cmp.rate_ok = intervals_overlap(cmp.ours_lo, cmp.ours_hi, cmp.thesis_lo, cmp.thesis_hi);
      } else {
        // no printed interval (table 4.4): compare with the interval of the printed rate
        const Interval t = printed_rate_interval(cmp.thesis_pct);
        cmp.thesis_lo = 100.0 * t.low;
        cmp.thesis_hi = 100.0 * t.high;
        cmp.has_rate = true;
        cmp.rate_ok = intervals_overlap(cmp.ours_lo, cmp.ours_hi, cmp.thesis_lo, cmp.thesis_hi);
      }
      if (!wi && any && th.col("mean_delay_s") >= 0) {
        const double td = parse_number(th.cell(r, "mean_delay_s"));
        const double ts = parse_number(th.cell(r, "std_delay_s"));
        const double tn = std::round(parse_number(th.cell(r, "correct_isolation_pct")) * 3.0);
        if (std::isfinite(td) && tn >= 2 && std::isfinite(ts)) {
          cmp.has_delay = true;
          cmp.ours_delay_s = s.delay_s.mean() + spec.thesis_delay_offset_s;
          cmp.thesis_delay_s = td;
          cmp.delay_tol_s = delay_tolerance_s(td, ts, tn);
          cmp.delay_ok = std::abs(cmp.ours_delay_s - td) <= cmp.delay_tol_s;
        }
      }
    } else {
      cmp.label += " (not run: NA in the thesis)";
    }
    rep.isolation_summaries.push_back(s);
    rep.ours.rows.push_back(std::move(row));
    rep.rows.push_back(cmp);
  }
  return rep;
}

}  // namespace

Reproduction reproduce_table(const TableSpec& spec, const GroupModel& group, long runs, std::uint64_t seed,
                             int threads, const ProgressFn& progress) {
  if (is_isolation(spec.kind)) return reproduce_isolation(spec, group, runs, seed, threads, progress);
  Reproduction rep = start_reproduction(spec, runs, seed);
  const CsvTable& th = rep.thesis;
  const std::size_t nrows = th.rows.size();
  const char* key_col = spec.kind == TableKind::false_alarm     ? "tau_deg_s"
                        : spec.kind == TableKind::step_detection ? "fault_magnitude_deg_s"
                                                                 : "ramp_slope_deg_s2";

  // One trial per distinct fault value; every tau of those rows is evaluated on the same runs.
  std::vector<DetectionTrial> trials;
  std::vector<std::pair<std::size_t, std::size_t>> where(nrows);  // row -> (trial, tau index)
  std::map<double, std::size_t> trial_of_value;
  for (std::size_t r = 0; r < nrows; ++r) {
    const double tau = parse_number(th.cell(r, "tau_deg_s"));
    const double value = spec.kind == TableKind::false_alarm ? 0.0 : parse_number(th.cell(r, key_col));
    auto it = trial_of_value.find(value);
    if (it == trial_of_value.end()) {
      DetectionTrial t;
      t.group = group;
      t.trajectory.kind = spec.trajectory;
      t.duration_s = spec.duration_s;
      if (spec.kind != TableKind::false_alarm) {
        FaultSpec f;
        f.type = spec.kind == TableKind::step_detection ? FaultType::step : FaultType::ramp;
        f.channel = 0;  // sensor 1; the tetrahedron and the Class I cone are symmetric
        f.onset_s = spec.onset_s;
        f.magnitude_deg_s = value;
        f.slope_deg_s2 = value;
        t.fault = f;
      }
      it = trial_of_value.emplace(value, trials.size()).first;
      trials.push_back(std::move(t));
    }
    auto& taus = trials[it->second].taus_deg_s;
    where[r] = {it->second, taus.size()};
    taus.push_back(tau);
  }

  const auto outcomes = run_trials(trials, runs, seed, threads, progress);

  for (std::size_t r = 0; r < nrows; ++r) {
    const auto [ti, ki] = where[r];
    const DetectionSummary s = summarize_detection(trials[ti], outcomes[ti], ki);
    rep.summaries.push_back(s);
    std::vector<std::string> row = th.rows[r];
    auto set = [&](const char* name, const std::string& v) {
      const int c = th.col(name);
      if (c >= 0) row[static_cast<std::size_t>(c)] = v;
    };
    set("n_runs", std::to_string(runs));
    const bool any = s.detections > 0;
    const bool single = s.detections == 1;
    RowComparison cmp;
    const double key = parse_number(th.cell(r, key_col));
    cmp.label = std::string(spec.kind == TableKind::false_alarm ? "tau=" : spec.kind == TableKind::step_detection ? "step=" : "slope=") +
                fmt("%g", key);
    for (const auto& a : thesis_anomalies())
      if (a.table_id == spec.id && std::abs(a.key_value - key) <= 1e-12 * std::max(1.0, std::abs(key))) cmp.anomaly = a.note;
    if (spec.kind != TableKind::ramp_detection) {
      const char* rate_col = spec.kind == TableKind::false_alarm ? "false_alarm_pct" : "detection_rate_pct";
      set(rate_col, fmt("%.2f", 100.0 * s.rate()));
      set("cp_low_pct", fmt("%.2f", 100.0 * s.cp.low));
      set("cp_high_pct", fmt("%.2f", 100.0 * s.cp.high));
      cmp.has_rate = true;
      cmp.ours_pct = 100.0 * s.rate();
      cmp.ours_lo = 100.0 * s.cp.low;
      cmp.ours_hi = 100.0 * s.cp.high;
      cmp.thesis_pct = parse_number(th.cell(r, rate_col));
      cmp.thesis_lo = parse_number(th.cell(r, "cp_low_pct"));
      cmp.thesis_hi = parse_number(th.cell(r, "cp_high_pct"));
      cmp.rate_ok = intervals_overlap(cmp.ours_lo, cmp.ours_hi, cmp.thesis_lo, cmp.thesis_hi);
    }
    if (spec.kind == TableKind::step_detection) {
      set("mean_delay_s", any ? fmt("%.4f", s.delay_s.mean()) : "");
      set("std_delay_s", any && !single ? fmt("%.4f", s.delay_s.stddev()) : "");
    } else if (spec.kind == TableKind::ramp_detection) {
      set("mean_magnitude_at_detection_deg_s", any ? fmt("%.3E", s.magnitude_at_detection_deg_s.mean()) : "");
      set("mean_delay_s", any ? fmt("%.3E", s.delay_s.mean()) : "");
      set("std_delay_s", any && !single ? fmt("%.3E", s.delay_s.stddev()) : "");
    }
    if (spec.kind != TableKind::false_alarm) {
      const double th_delay = parse_number(th.cell(r, "mean_delay_s"));
      const double th_std = parse_number(th.cell(r, "std_delay_s"));
      const double th_det = spec.kind == TableKind::ramp_detection
                                ? parse_number(th.cell(r, "n_runs"))
                                : std::round(parse_number(th.cell(r, "detection_rate_pct")) * parse_number(th.cell(r, "n_runs")) / 100.0);
      // A mean over fewer than 2 detections has no standard error: it is shown, not judged.
      if (any && std::isfinite(th_delay) && th_det >= 2 && std::isfinite(th_std)) {
        cmp.has_delay = true;
        cmp.ours_delay_s = s.delay_s.mean() + spec.thesis_delay_offset_s;
        cmp.thesis_delay_s = th_delay;
        cmp.delay_tol_s = delay_tolerance_s(th_delay, th_std, th_det);
        cmp.delay_ok = std::abs(cmp.ours_delay_s - th_delay) <= cmp.delay_tol_s;
      }
    }
    rep.ours.rows.push_back(std::move(row));
    rep.rows.push_back(cmp);
  }
  return rep;
}

void print_comparison(const Reproduction& rep, std::FILE* out) {
  std::fprintf(out, "\nTable %s (%s): ours (%ld runs, seed %llu) against the thesis (300 runs)\n", rep.spec.id.c_str(),
               rep.spec.group.c_str(), rep.runs, static_cast<unsigned long long>(rep.seed));
  std::fprintf(out, "%-16s %26s %26s %9s %9s %9s  %s\n", "row", "ours % [95% CP]", "thesis % [95% CP]", "delay", "thesis",
               "tol", "flag");
  for (const auto& r : rep.rows) {
    char ours[64] = "";
    char thesis[64] = "";
    char d1[32] = "";
    char d2[32] = "";
    char tol[32] = "";
    if (r.has_rate) {
      std::snprintf(ours, sizeof ours, "%6.2f [%6.2f, %6.2f]", r.ours_pct, r.ours_lo, r.ours_hi);
      std::snprintf(thesis, sizeof thesis, "%6.2f [%6.2f, %6.2f]", r.thesis_pct, r.thesis_lo, r.thesis_hi);
    }
    if (r.has_delay) {
      std::snprintf(d1, sizeof d1, "%.4f", r.ours_delay_s);
      std::snprintf(d2, sizeof d2, "%.4f", r.thesis_delay_s);
      std::snprintf(tol, sizeof tol, "%.4f", r.delay_tol_s);
    }
    std::string flag = "ok";
    if (!r.rate_ok) flag = "NO-OVERLAP";
    if (!r.delay_ok) flag = flag == "ok" ? "DELAY" : flag + "+DELAY";
    if (!r.wrong_ok) flag = flag == "ok" ? "WRONG" : flag + "+WRONG";
    if (r.has_wrong) {
      char w[48];
      std::snprintf(w, sizeof w, "  wrong %.2f vs %.2f", r.ours_wrong_pct, r.thesis_wrong_pct);
      flag += w;
    }
    if (!r.ok() && !r.anomaly.empty()) flag += " (thesis anomaly: " + r.anomaly + ")";
    else if (!r.anomaly.empty()) flag += " (thesis anomaly noted)";
    std::fprintf(out, "%-16s %26s %26s %9s %9s %9s  %s\n", r.label.c_str(), ours, thesis, d1, d2, tol, flag.c_str());
  }
  const long bad = rep.unexplained_mismatches();
  if (rep.spec.thesis_delay_offset_s != 0.0)
    std::fprintf(out, "(delays compared as ours + %.2f s: this table's thesis delay convention, see docs/reproduction.md)\n",
                 rep.spec.thesis_delay_offset_s);
  std::fprintf(out, "%zu rows, %ld unexplained mismatches\n", rep.rows.size(), bad);
}

void plot_reproduction(const Reproduction& rep, const std::string& png_path) {
  const auto& spec = rep.spec;
  const bool fa = spec.kind == TableKind::false_alarm;
  const bool ramp = spec.kind == TableKind::ramp_detection;
  const bool iso = is_isolation(spec.kind);
  const bool wi = spec.kind == TableKind::wrong_isolation;
  const char* key_col = fa || wi ? (wi ? "phi_deg_s" : "tau_deg_s")
                        : (ramp || spec.kind == TableKind::ramp_isolation) ? "ramp_slope_deg_s2" : "fault_magnitude_deg_s";
  std::string group = spec.group;  // '_' would be a subscript in gnuplot's enhanced text
  std::replace(group.begin(), group.end(), '_', '-');
  std::ostringstream o, t;  // the points, inline in the script as datablocks $ours and $thesis
  {
    std::vector<std::size_t> idx(rep.rows.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return parse_number(rep.thesis.cell(a, key_col)) < parse_number(rep.thesis.cell(b, key_col));
    });
    for (std::size_t i : idx) {
      double x = parse_number(rep.thesis.cell(i, key_col));
      if (fa) x *= 1e5;
      if (iso) {
        const auto& r = rep.rows[i];
        if (rep.isolation_summaries[i].runs == 0) continue;  // NA cell, not run
        o << x << ' ' << r.ours_pct << ' ' << r.ours_lo << ' ' << r.ours_hi << '\n';
        t << x << ' ' << r.thesis_pct << ' ' << r.thesis_lo << ' ' << r.thesis_hi << '\n';
        continue;
      }
      const auto& s = rep.summaries[i];
      if (ramp) {
        if (s.detections == 0) continue;
        const double slope = parse_number(rep.thesis.cell(i, key_col));
        const double m = s.magnitude_at_detection_deg_s.mean();
        const double sd = slope * s.delay_s.stddev();
        o << x << ' ' << m << ' ' << std::max(m - sd, m * 1e-3) << ' ' << m + sd << '\n';
        const double tm = parse_number(rep.thesis.cell(i, "mean_magnitude_at_detection_deg_s"));
        const double tsd = slope * parse_number(rep.thesis.cell(i, "std_delay_s"));
        t << x << ' ' << tm << ' ' << std::max(tm - tsd, tm * 1e-3) << ' ' << tm + tsd << '\n';
      } else {
        const auto& r = rep.rows[i];
        o << x << ' ' << r.ours_pct << ' ' << r.ours_lo << ' ' << r.ours_hi << '\n';
        t << x << ' ' << r.thesis_pct << ' ' << r.thesis_lo << ' ' << r.thesis_hi << '\n';
      }
    }
  }
  std::ostringstream g;
  g << "set terminal pngcairo size 900,600 enhanced font 'sans,11'\n";
  g << "set output " << gnuplot_output(png_path) << "\n";
  g << "$ours << EOD\n" << o.str() << "EOD\n$thesis << EOD\n" << t.str() << "EOD\n";
  g << "set grid\nset key top left\n";
  if (iso) {
    const char* what = wi ? "wrong isolations" : "correct isolations";
    g << "set title 'Table " << spec.id << ": " << what << " (" << group << ", " << rep.runs << " runs)'\n";
    if (wi) g << "set xlabel 'phi (deg/s)'\n";
    else g << "set logscale x\nset format x '10^{%L}'\nset xlabel '" << (spec.kind == TableKind::ramp_isolation ? "ramp slope (deg/s^2)" : "step magnitude (deg/s)") << "'\n";
    g << "set ylabel '" << what << " (%)'\nset yrange [-2:102]\nset key " << (wi ? "top right" : "bottom right") << "\n";
  } else if (fa) {
    g << "set title 'Table " << spec.id << ": false-alarm rate vs tolerance (" << group << ", " << rep.runs << " runs)'\n";
    g << "set xlabel 'tau x 10^5 (deg/s)'\nset ylabel 'false alarms (%)'\nset yrange [-2:102]\nset key top right\n";
  } else if (ramp) {
    g << "set title 'Table " << spec.id << ": ramp magnitude at detection (" << group << ", " << rep.runs << " runs)'\n";
    g << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\nset xlabel 'ramp slope (deg/s^2)'\nset ylabel 'fault magnitude at detection (deg/s)'\n";
  } else {
    g << "set title 'Table " << spec.id << ": step detection rate (" << group << ", " << rep.runs << " runs)'\n";
    g << "set logscale x\nset format x '10^{%L}'\nset xlabel 'step magnitude (deg/s)'\nset ylabel 'detected (%)'\nset yrange [-2:102]\n";
  }
  const char* band = ramp ? "ours +- 1 std" : "ours 95% Clopper-Pearson";
  const char* style = wi ? "points pt 7" : "linespoints lw 2 pt 7";
  const char* pts = ramp ? "thesis +- 1 std" : "thesis with its 95% interval";
  if (wi)  // a grid of (eps, phi): points with their intervals, no band
    g << "plot $ours using 1:2:3:4 with yerrorbars lc rgb '#1060c0' pt 7 title 'ours with its 95% interval', \\\n  ";
  else
    g << "plot $ours using 1:3:4 with filledcurves lc rgb '#a0c8f0' fs transparent solid 0.5 title '" << band
      << "', \\\n  $ours using 1:2 with " << style << " lc rgb '#1060c0' title 'ours', \\\n  ";
  g << "$thesis using 1:2:3:4 with yerrorbars lc rgb '#d04010' pt 5 title '" << pts << "'\n";
  run_gnuplot(g.str(), png_path);
}

}  // namespace fdi::mc
