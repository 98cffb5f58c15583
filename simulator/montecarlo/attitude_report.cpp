// The attitude study's tables: Markdown (attitude_markdown) and CSV (attitude_runs_csv,
// attitude_drop_csv).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "attitude_detail.hpp"
#include "attitude_study.hpp"

namespace fdi::mc {

using attitude_detail::axis_name;
using attitude_detail::deg;
using attitude_detail::errors_at;
using attitude_detail::max_of;
using attitude_detail::median;
using attitude_detail::num;
using attitude_detail::report_steps;
using attitude_detail::runs_of;

namespace attitude_detail {

/// The runs of magnitude m.
std::vector<const AttitudeRun*> runs_of(const config::AttitudeStudy& s, const AttitudeResult& r, std::size_t m) {
  std::vector<const AttitudeRun*> out;
  const std::size_t per = r.recordings.size() * static_cast<std::size_t>(s.runs_per_recording);
  for (std::size_t i = m * per; i < (m + 1) * per && i < r.runs.size(); ++i) out.push_back(&r.runs[i]);
  return out;
}

std::vector<double> errors_at(const std::vector<const AttitudeRun*>& runs, int e, long step) {
  std::vector<double> v;
  for (const auto* run : runs) v.push_back(run->error_deg[static_cast<std::size_t>(e)][static_cast<std::size_t>(step)]);
  return v;
}

/// The report times and the horizon, as steps and labels.
std::vector<std::pair<long, std::string>> report_steps(const config::AttitudeStudy& s, const AttitudeResult& r) {
  std::vector<std::pair<long, std::string>> out;
  for (double t : s.report_times_s) out.emplace_back(std::lround(t / r.dt_s), num("%g s", t));
  out.emplace_back(r.horizon_n, num("%g s", s.horizon_s));
  return out;
}

}  // namespace attitude_detail

namespace {

/// Median (over runs) of error / (M x d) in the ratio check of (d): near 1/4 when one unit of
/// four carries the step for d seconds and the body barely turns meanwhile.
constexpr double kRatioLow = 0.2;
constexpr double kRatioHigh = 0.3;

/// The study, its group, its runs and what the estimators are.
void markdown_intro(std::ostream& o, const config::AttitudeStudy& s, const AttitudeResult& r) {
  const std::size_t units = s.group.units.size();
  double recorded = 0.0;
  for (double d : r.durations_s) recorded += d;
  o << "# What a rate fault costs the attitude: " << s.name << "\n\n";
  o << "Study `" << s.file << "`: group " << s.group.name << " (" << units << " units, strategy " << s.group.isolation.plugin
    << "), " << r.recordings.size() << " recording(s) (" << num("%.1f", recorded / 60.0) << " min), "
    << s.runs_per_recording << " run(s) per recording and magnitude, master seed " << s.seed
    << ". Each run: a step on one axis of one unit (unit, axis and onset drawn per run from its seed, the same at every "
       "magnitude; onset uniform from "
    << num("%g", s.fault.onset_start_s) << " s after the start to " << num("%g", s.fault.onset_end_margin_s)
    << " s before the end). The attitude is integrated from the onset (q <- q exp(w dt/2)) by each estimator and "
       "compared with the SAME estimator on the fault-free values, so the angle between the two is what the fault "
       "costs: (a) the faulty unit alone; (b) the plain mean of the "
    << units << " units; (c) the service's recovered rate (the pipeline's estimate; its twin is a second replay of "
       "the recording without the fault). Errors in deg, median / max over the runs.\n\n";
}

/// One magnitude: each estimator's error at the report times, (c)'s isolation.
void markdown_magnitude(std::ostream& o, const config::AttitudeStudy& s, const AttitudeResult& r, std::size_t m,
                        const std::vector<std::pair<long, std::string>>& steps) {
  const std::size_t units = s.group.units.size();
  const double mag = s.magnitudes_deg_s[m];
  const auto runs = runs_of(s, r, m);
  o << "## Step of " << num("%g", mag) << " deg/s (" << runs.size() << " runs)\n\n";
  o << "| estimator |";
  for (const auto& st : steps) o << " at " << st.second << " |";
  o << " at " << num("%g", s.horizon_s) << " s / (M x " << num("%g", s.horizon_s) << " s) |\n|---|";
  for (std::size_t i = 0; i <= steps.size(); ++i) o << "---|";
  o << "\n";
  for (int e = 0; e < kAttitudeEstimators; ++e) {
    o << "| " << estimator_label(e) << " |";
    for (const auto& st : steps) {
      const auto v = errors_at(runs, e, st.first);
      o << " " << deg(median(v)) << " / " << deg(max_of(v)) << " |";
    }
    o << " " << num("%.3f", median(errors_at(runs, e, r.horizon_n)) / (mag * s.horizon_s)) << " |\n";
  }
  std::vector<double> delays;
  long correct = 0, wrong = 0, missed = 0, false_alarms = 0;
  for (const auto* run : runs) {
    if (run->false_alarm) ++false_alarms;
    if (run->isolate_k < 0) {
      ++missed;
      continue;
    }
    if (run->correct) {
      ++correct;
      delays.push_back(static_cast<double>(run->isolate_k - run->onset_k) * r.dt_s);
    } else {
      ++wrong;
    }
  }
  o << "\n(c) the service isolated the faulty channel in " << correct << " of " << runs.size()
    << " runs within the horizon";
  if (wrong) o << " (" << wrong << " wrong first commit(s))";
  if (missed) o << " (" << missed << " not isolated within " << num("%g", s.horizon_s) << " s)";
  if (false_alarms) o << " (" << false_alarms << " with an alarm before the onset)";
  o << "; isolation delay median " << num("%.3f", median(delays)) << " s, max " << num("%.3f", max_of(delays)) << " s";
  // what (c) had lost by its isolation, against a quarter of the step over the delay, and after
  std::vector<double> at_iso, quarter, rest;
  for (const auto* run : runs) {
    if (!run->correct) continue;
    const long k = run->isolate_k - run->onset_k;
    const double e_iso = run->error_deg[kService][static_cast<std::size_t>(k)];
    at_iso.push_back(e_iso);
    quarter.push_back(mag * static_cast<double>(k) * r.dt_s / static_cast<double>(units));
    rest.push_back(static_cast<double>(run->error_deg[kService][static_cast<std::size_t>(r.horizon_n)]) - e_iso);
  }
  if (!at_iso.empty())
    o << ". At its isolation (c) had lost " << deg(median(at_iso)) << " deg (median; M x delay / " << units << ": "
      << deg(median(quarter)) << " deg), and from there to the horizon " << deg(median(rest)) << " deg more";
  o << ".\n";
  if (mag * s.horizon_s > 180.0)
    o << "\nThe angle between two attitudes is at most 180 deg: (a)'s error folds back once M t passes 180 deg.\n";
  o << "\n";
}

/// (d): the faulty unit dropped d seconds after the onset, every magnitude and delay, the ratio check.
void markdown_drop(std::ostream& o, const config::AttitudeStudy& s, const AttitudeResult& r) {
  const std::size_t units = s.group.units.size();
  // (d)
  o << "## (d) The faulty unit dropped d seconds after the onset\n\n";
  o << "The mean of the " << units << " units, each channel corrected by its bias relative to the array (the strategy's "
       "calibration report at the end of its calibration, fault-free replay), with the faulty unit dropped d s after "
       "the onset (then the bias-corrected mean of the other "
    << units - 1 << "), against the same estimator on the clean values (the same drop): the error at the horizon ("
    << num("%g", s.horizon_s) << " s). Ratio: error / (M x d), median over the runs (min, max); one unit of " << units
    << " carries the step for d seconds, so about 1/" << units
    << " is expected while the body barely turns during d. Turned: how far the body rotated from the onset to the drop "
       "(median). Vs all: the same faulty estimator against the clean bias-corrected mean of all "
    << units << " units (the fault's cost plus what dropping a unit costs), median.\n\n";
  o << "| M deg/s | d s | M x d deg | error median | error max | ratio median (min, max) | turned deg | vs all median |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> off;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t m = 0; m < s.magnitudes_deg_s.size(); ++m) {
    const double mag = s.magnitudes_deg_s[m];
    const auto runs = runs_of(s, r, m);
    for (std::size_t d = 0; d < s.isolation_delays_s.size(); ++d) {
      const double md = mag * s.isolation_delays_s[d];
      std::vector<double> err, ratio, turned, all;
      for (const auto* run : runs) {
        err.push_back(run->drop_deg[d]);
        ratio.push_back(run->drop_deg[d] / md);
        turned.push_back(run->turned_deg[d]);
        all.push_back(run->drop_vs_all_deg[d]);
      }
      const double rm = median(ratio);
      lo = std::min(lo, rm);
      hi = std::max(hi, rm);
      if (!(rm >= kRatioLow && rm <= kRatioHigh))
        off.push_back(num("%g", mag) + " deg/s x " + num("%g", s.isolation_delays_s[d]) + " s (" + num("%.3f", rm) + ")");
      const double ratio_lo = *std::min_element(ratio.begin(), ratio.end());
      const double ratio_hi = *std::max_element(ratio.begin(), ratio.end());
      o << "| " << num("%g", mag) << " | " << num("%g", s.isolation_delays_s[d]) << " | " << num("%g", md) << " | "
        << deg(median(err)) << " | " << deg(max_of(err)) << " | " << num("%.3f", rm) << " (" << num("%.3f", ratio_lo)
        << ", " << num("%.3f", ratio_hi) << ") | " << deg(median(turned)) << " | " << deg(median(all)) << " |\n";
    }
  }
  o << "\nRatio check: the median ratio ranges from " << num("%.3f", lo) << " to " << num("%.3f", hi) << " over the "
    << s.magnitudes_deg_s.size() * s.isolation_delays_s.size() << " cells";
  if (off.empty()) {
    o << ": near 1/" << units << " (within [" << num("%g", kRatioLow) << ", " << num("%g", kRatioHigh)
      << "]) everywhere, as expected for one unit of " << units << ".\n";
  } else {
    o << ". NOT near 1/" << units << " (outside [" << num("%g", kRatioLow) << ", " << num("%g", kRatioHigh)
      << "]) in: ";
    for (std::size_t i = 0; i < off.size(); ++i) o << (i ? "; " : "") << off[i];
    o << ". An error added along one body axis while the body turns about another no longer lines up with the "
         "error already accumulated, so the angle grows slower than M d / "
      << units << " when the body turns during d (column 'turned'); a unit without a sample leaves the mean to the "
         "others, which weighs the faulty unit more.\n";
  }
}

/// The fault-free replays (they should not isolate anything) and the plots.
void markdown_clean(std::ostream& o, const AttitudeResult& r, const std::vector<std::string>& plots) {
  long clean_iso = 0;
  for (const auto& c : r.clean_isolated) clean_iso += c.empty() ? 0 : 1;
  o << "\nFault-free replays (the twins of (c)): " << clean_iso << " of " << r.recordings.size()
    << " isolated a channel.\n";
  if (!plots.empty()) {
    o << "\n";
    for (const auto& p : plots) o << "![" << std::filesystem::path(p).stem().string() << "](" << p << ")\n";
  }
}

}  // namespace

std::string attitude_markdown(const config::AttitudeStudy& s, const AttitudeResult& r, const std::vector<std::string>& plots) {
  std::ostringstream o;
  markdown_intro(o, s, r);
  const auto steps = report_steps(s, r);
  for (std::size_t m = 0; m < s.magnitudes_deg_s.size(); ++m) markdown_magnitude(o, s, r, m, steps);
  markdown_drop(o, s, r);
  markdown_clean(o, r, plots);
  return o.str();
}

CsvTable attitude_runs_csv(const config::AttitudeStudy& s, const AttitudeResult& r) {
  CsvTable t;
  const auto steps = report_steps(s, r);
  t.header = {"recording", "run", "unit", "axis", "onset_s", "magnitude_deg_s"};
  const char* keys[] = {"unit", "mean", "service"};
  for (const char* k : keys)
    for (const auto& st : steps) t.header.push_back(std::string("error_") + k + "_" + num("%g", static_cast<double>(st.first) * r.dt_s) + "s_deg");
  t.header.insert(t.header.end(), {"isolation", "isolation_delay_s", "isolated_channels", "false_alarm"});
  for (const auto& run : r.runs) {
    std::vector<std::string> row{r.recordings[static_cast<std::size_t>(run.recording)], std::to_string(run.run + 1),
                                 s.group.units[static_cast<std::size_t>(run.fault.unit)].name, axis_name(run.fault.axis),
                                 num("%.4f", static_cast<double>(run.onset_k) * r.dt_s), num("%g", run.fault.spec.magnitude_deg_s)};
    for (int e = 0; e < kAttitudeEstimators; ++e)
      for (const auto& st : steps)
        row.push_back(num("%.5g", run.error_deg[static_cast<std::size_t>(e)][static_cast<std::size_t>(st.first)]));
    row.push_back(run.isolate_k < 0 ? "missed" : run.correct ? "correct" : "wrong");
    row.push_back(run.isolate_k < 0 ? "" : num("%.4f", static_cast<double>(run.isolate_k - run.onset_k) * r.dt_s));
    std::string ch;
    for (int c : run.first_isolated) ch += (ch.empty() ? "" : " ") + std::to_string(c + 1);
    row.push_back(run.isolate_k < 0 ? "" : ch);
    row.push_back(run.false_alarm ? "1" : "0");
    t.rows.push_back(std::move(row));
  }
  return t;
}

CsvTable attitude_drop_csv(const config::AttitudeStudy& s, const AttitudeResult& r) {
  CsvTable t;
  t.header = {"recording", "run",     "unit",       "axis",           "onset_s",    "magnitude_deg_s",
              "delay_s",   "m_x_d_deg", "error_deg", "ratio",          "turned_deg", "vs_all_deg"};
  for (const auto& run : r.runs)
    for (std::size_t d = 0; d < s.isolation_delays_s.size(); ++d) {
      const double md = run.fault.spec.magnitude_deg_s * s.isolation_delays_s[d];
      t.rows.push_back({r.recordings[static_cast<std::size_t>(run.recording)], std::to_string(run.run + 1),
                        s.group.units[static_cast<std::size_t>(run.fault.unit)].name, axis_name(run.fault.axis),
                        num("%.4f", static_cast<double>(run.onset_k) * r.dt_s), num("%g", run.fault.spec.magnitude_deg_s),
                        num("%g", s.isolation_delays_s[d]), num("%g", md), num("%.5g", run.drop_deg[d]),
                        num("%.4f", run.drop_deg[d] / md), num("%.4g", run.turned_deg[d]), num("%.5g", run.drop_vs_all_deg[d])});
    }
  return t;
}

}  // namespace fdi::mc
