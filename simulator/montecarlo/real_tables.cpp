#include "real_tables.hpp"

#include <cmath>
#include <cstdio>

#include "fdi/simulation/statistics.hpp"

namespace fdi::mc {

namespace {

double pct(long k, long n) { return n > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : std::nan(""); }

/// count, %, CP low %, CP high % as CSV cells.
std::vector<std::string> rate_csv(long k, long n) {
  const Interval ci = n > 0 ? clopper_pearson(k, n) : Interval{std::nan(""), std::nan("")};
  return {std::to_string(k), fmt("%.2f", pct(k, n)), fmt("%.2f", 100.0 * ci.low), fmt("%.2f", 100.0 * ci.high)};
}

/// "97.50 [96.41, 98.34]" (percent, 95 % Clopper-Pearson).
std::string rate_md(long k, long n) {
  if (n <= 0) return "-";
  const Interval ci = clopper_pearson(k, n);
  return fmt("%.2f", pct(k, n)) + " [" + fmt("%.2f", 100.0 * ci.low) + ", " + fmt("%.2f", 100.0 * ci.high) + "]";
}

std::string strategy_name(const config::ExperimentConfig& e) {
  return e.group.isolation.plugin.empty() ? std::string("none") : e.group.isolation.plugin;
}

std::string fault_type(const config::ExperimentConfig& e) {
  if (!e.recording_fault) return "none";
  return e.recording_fault->dropout ? "dropout" : to_string(e.recording_fault->spec.type);
}

std::string unit_cell(const config::ExperimentConfig& e) {
  const auto& f = *e.recording_fault;
  return f.unit < 0 ? "random" : e.group.units[static_cast<std::size_t>(f.unit)].name;
}

std::string axis_cell(const config::ExperimentConfig& e) {
  const auto& f = *e.recording_fault;
  if (f.target == FaultTarget::unit) return "xyz";
  return f.axis < 0 ? "random" : std::string(1, "xyz"[f.axis]);
}

std::string value_cell(const config::ExperimentConfig& e, double v) { return e.sweep_parameter.empty() ? "" : fmt("%g", v); }

/// What the runs replay, for the Markdown headers.
std::string setup_line(const config::ExperimentConfig& e, const RealResult& r) {
  const GroupModel& g = e.group;
  char b[512];
  std::snprintf(b, sizeof b, "strategy `%s`, group `%s` (%zu units, %ld channels, %g Hz); %ld recording(s), %.1f min of data",
                strategy_name(e).c_str(), g.name.c_str(), g.units.size(), static_cast<long>(g.h.rows()), g.sample_rate_hz,
                r.recordings, r.recorded_s / 60.0);
  std::string line = b;
  if (!r.skipped.empty()) {
    line += "; " + std::to_string(r.skipped.size()) + " skipped (";
    for (std::size_t i = 0; i < r.skipped.size(); ++i)
      line += (i ? "; " : "") + ("`" + r.skipped[i].name + "` " + r.skipped[i].reason);
    line += ")";
  }
  return line;
}

std::string list_channels(const GroupModel& g, const std::vector<int>& cs) {
  std::string s;
  for (int c : cs) s += (s.empty() ? "" : ", ") + channel_name(g, c);
  return s;
}

std::string seconds_cell(long k, double rate_hz) { return k < 0 ? "" : fmt("%.3f", static_cast<double>(k) / rate_hz); }

}  // namespace

std::string fmt_seconds(double s) { return fmt("%.3g", s) + " s"; }

DelayStats delay_stats(const std::vector<double>& d) {
  DelayStats s;
  s.n = static_cast<long>(d.size());
  if (d.empty()) {
    s.mean = s.median = s.p95 = s.max = std::nan("");
    return s;
  }
  double sum = 0.0;
  for (double x : d) sum += x;
  s.mean = sum / static_cast<double>(d.size());
  const std::size_t n = d.size();
  s.median = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n) - 1e-9));
  s.p95 = d[std::max<std::size_t>(rank, 1) - 1];
  s.max = d.back();
  return s;
}

CsvTable real_isolation_csv(const config::ExperimentConfig& e, const RealResult& r) {
  CsvTable t;
  t.header = {"experiment", "strategy", "group", "fault_type", "target", "unit", "axis", "swept_parameter", "swept_value",
              "recordings", "n_runs", "correct", "correct_pct", "cp_low_pct", "cp_high_pct", "wrong", "wrong_pct",
              "wrong_cp_low_pct", "wrong_cp_high_pct", "wrong_with_target", "missed", "missed_pct", "missed_cp_low_pct",
              "missed_cp_high_pct", "false_alarm_runs", "false_alarm_pct", "false_alarm_cp_low_pct",
              "false_alarm_cp_high_pct", "strategy_errors", "mean_delay_s", "median_delay_s", "p95_delay_s", "max_delay_s"};
  for (const auto& row : r.rows) {
    std::vector<std::string> c{e.name, strategy_name(e), e.group.name, fault_type(e), to_string(e.recording_fault->target),
                               unit_cell(e), axis_cell(e), e.sweep_parameter, value_cell(e, row.value),
                               std::to_string(r.recordings), std::to_string(row.runs)};
    for (long k : {row.correct, row.wrong}) {
      const auto cells = rate_csv(k, row.runs);
      c.insert(c.end(), cells.begin(), cells.end());
    }
    c.push_back(std::to_string(row.wrong_with_target));
    for (long k : {row.missed, row.false_alarms}) {
      const auto cells = rate_csv(k, row.runs);
      c.insert(c.end(), cells.begin(), cells.end());
    }
    c.push_back(std::to_string(row.strategy_errors));
    const DelayStats d = delay_stats(row.delays_s);
    for (double x : {d.mean, d.median, d.p95, d.max}) c.push_back(fmt("%.4f", x));
    t.rows.push_back(std::move(c));
  }
  return t;
}

std::string real_isolation_markdown(const config::ExperimentConfig& e, const RealResult& r, const RealRunSettings& s) {
  const RecordingFaultPlan& f = *e.recording_fault;
  std::string md = "## " + e.name + ": " + fault_type(e) + " isolation on real data\n\n";
  md += setup_line(e, r) + "; " + std::to_string(s.runs_per_recording) + " run(s) per recording, seed " +
        std::to_string(s.seed) + ".\n";
  md += "Fault: " + fault_type(e) + " in " + (f.target == FaultTarget::unit ? "all three axes of one unit" : "one axis") +
        " (unit " + unit_cell(e) + (f.target == FaultTarget::axis ? ", axis " + axis_cell(e) : std::string()) +
        "), onset uniform from " + fmt("%g", f.onset_start_s) + " s after the start to " + fmt("%g", f.onset_end_margin_s) +
        " s before the end";
  if (f.spec.duration_s > 0.0 && e.sweep_parameter != "duration_s") md += ", lasting " + fmt("%g", f.spec.duration_s) + " s";
  md += ". Correct: the first commit is exactly the faulty channel" +
        std::string(f.target == FaultTarget::unit ? "s (the unit's three, at once)" : "") +
        ", at or after the onset; wrong: any other first commit; missed: none. Delay: first commit - onset + 1 sample.";
  if (f.dropout) md += " A dropout is a silent unit, not a wrong one: missed (nothing committed) is the wanted outcome.";
  md += "\n\n";
  const std::string key = e.sweep_parameter.empty() ? "fault" : e.sweep_parameter;
  md += "| " + key +
        " | runs | correct % [95 % CP] | wrong % [95 % CP] | wrong, held the fault | missed % [95 % CP] | false alarm before onset % [95 % CP] | delay mean / median / p95 / max (s) | strategy errors |\n";
  md += "|---:|---:|---|---|---:|---|---|---|---:|\n";
  for (const auto& row : r.rows) {
    const DelayStats d = delay_stats(row.delays_s);
    const std::string delays = d.n ? fmt("%.3f", d.mean) + " / " + fmt("%.3f", d.median) + " / " + fmt("%.3f", d.p95) + " / " +
                                         fmt("%.3f", d.max)
                                   : "-";
    md += "| " + (e.sweep_parameter.empty() ? fault_type(e) : fmt("%g", row.value)) + " | " + std::to_string(row.runs) +
          " | " + rate_md(row.correct, row.runs) + " | " + rate_md(row.wrong, row.runs) + " | " +
          std::to_string(row.wrong_with_target) + " | " + rate_md(row.missed, row.runs) + " | " +
          rate_md(row.false_alarms, row.runs) + " | " + delays + " | " + std::to_string(row.strategy_errors) + " |\n";
  }
  if (!r.replays.empty()) {
    md += "\n";
    md += real_false_alarm_markdown(e, r, s);
  }
  return md;
}

CsvTable real_false_alarm_csv(const config::ExperimentConfig& e, const RealResult& r) {
  CsvTable t;
  t.header = {"experiment", "strategy", "group", "recording", "source", "duration_s", "alarms", "alarms_per_hour",
              "isolations", "isolated_channels", "first_alarm_s", "first_isolation_s", "strategy_error",
              "recordings_with_alarm", "recordings_with_alarm_pct", "cp_low_pct", "cp_high_pct",
              "recordings_with_isolation", "recordings_with_isolation_pct", "isolation_cp_low_pct", "isolation_cp_high_pct"};
  long alarms = 0, isolations = 0, with_alarm = 0, with_iso = 0, errors = 0;
  double total_s = 0.0;
  const double rate = e.group.sample_rate_hz;
  for (const auto& rp : r.replays) {
    const RecordingOutcome& o = rp.outcome;
    alarms += o.alarms;
    isolations += o.isolations;
    with_alarm += o.alarms > 0;
    with_iso += o.isolations > 0;
    errors += o.strategy_error;
    total_s += rp.duration_s;
    std::string iso;
    for (int c : o.isolated) iso += (iso.empty() ? "" : " ") + std::to_string(c + 1);
    t.rows.push_back({e.name, strategy_name(e), e.group.name, rp.name, rp.source, fmt("%.3f", rp.duration_s),
                      std::to_string(o.alarms), fmt("%.3f", static_cast<double>(o.alarms) * 3600.0 / rp.duration_s),
                      std::to_string(o.isolations), iso, seconds_cell(o.alarm_k, rate), seconds_cell(o.isolate_k, rate),
                      o.strategy_error ? "yes" : "no", std::to_string(o.alarms > 0 ? 1 : 0), "", "", "",
                      std::to_string(o.isolations > 0 ? 1 : 0), "", "", ""});
  }
  const long n = static_cast<long>(r.replays.size());
  std::vector<std::string> total{e.name, strategy_name(e), e.group.name, "total", "", fmt("%.3f", total_s),
                                 std::to_string(alarms), fmt("%.3f", total_s > 0 ? static_cast<double>(alarms) * 3600.0 / total_s : std::nan("")),
                                 std::to_string(isolations), "", "", "", std::to_string(errors)};
  for (long k : {with_alarm, with_iso}) {
    const auto cells = rate_csv(k, n);
    total.insert(total.end(), cells.begin(), cells.end());
  }
  t.rows.push_back(std::move(total));
  return t;
}

std::string real_false_alarm_markdown(const config::ExperimentConfig& e, const RealResult& r, const RealRunSettings&) {
  const bool fa = e.protocol == config::Protocol::false_alarm;
  std::string md = fa ? "## " + e.name + ": false alarms on real data\n\n" + setup_line(e, r) + "; each replayed once, as it is.\n\n"
                      : std::string("Fault-free replays (each recording once, as it is):\n\n");
  md += "| recording | duration (s) | alarms | isolations | first alarm (s) | isolated | strategy error |\n";
  md += "|---|---:|---:|---:|---:|---|---|\n";
  long alarms = 0, isolations = 0, with_alarm = 0, with_iso = 0, errors = 0;
  double total_s = 0.0;
  const double rate = e.group.sample_rate_hz;
  for (const auto& rp : r.replays) {
    const RecordingOutcome& o = rp.outcome;
    alarms += o.alarms;
    isolations += o.isolations;
    with_alarm += o.alarms > 0;
    with_iso += o.isolations > 0;
    errors += o.strategy_error;
    total_s += rp.duration_s;
    md += "| " + rp.name + " | " + fmt("%.1f", rp.duration_s) + " | " + std::to_string(o.alarms) + " | " +
          std::to_string(o.isolations) + " | " + seconds_cell(o.alarm_k, rate) + " | " + list_channels(e.group, o.isolated) +
          " | " + (o.strategy_error ? o.error : "") + " |\n";
  }
  const double hours = total_s / 3600.0;
  const long n = static_cast<long>(r.replays.size());
  md += "| **total** | " + fmt("%.1f", total_s) + " (" + fmt("%.3f", hours) + " h) | " + std::to_string(alarms) + " (" +
        fmt("%.2f", hours > 0 ? static_cast<double>(alarms) / hours : std::nan("")) + " /h) | " + std::to_string(isolations) +
        " (" + fmt("%.2f", hours > 0 ? static_cast<double>(isolations) / hours : std::nan("")) + " /h) | | | " +
        std::to_string(errors) + " |\n\n";
  md += "Recordings with an alarm: " + std::to_string(with_alarm) + " of " + std::to_string(n) + " = " + rate_md(with_alarm, n) +
        " %; with an isolation: " + std::to_string(with_iso) + " of " + std::to_string(n) + " = " + rate_md(with_iso, n) +
        " % (95 % Clopper-Pearson).\n";
  return md;
}

CsvTable real_calibration_csv(const config::ExperimentConfig& e, const RealResult& r) {
  CsvTable t;
  // k: the epoch the strategy says its estimates are from (may be empty); taken_k / taken_s:
  // the epoch the report was read at (the first ready one after the calibration ended)
  t.header = {"experiment", "recording", "state", "k", "taken_k", "taken_s", "name", "unit", "unit_name", "channel",
              "channel_name", "value", "sigma"};
  const double rate = e.group.sample_rate_hz;
  for (const auto& rp : r.replays) {
    const RecordingOutcome& o = rp.outcome;
    if (!o.has_calibration) {
      t.rows.push_back({e.name, rp.name, "none", "", "", "", "", "", "", "", "", "", ""});
      continue;
    }
    const CalibrationReport& c = o.calibration;
    const std::string state = to_string(c.state);
    const std::string k = c.k >= 0 ? std::to_string(c.k) : "";
    const std::string taken_k = std::to_string(o.calibration_k);
    const std::string taken_s = seconds_cell(o.calibration_k, rate);
    if (c.entries.empty()) t.rows.push_back({e.name, rp.name, state, k, taken_k, taken_s, "", "", "", "", "", "", ""});
    for (const auto& en : c.entries) {
      const bool has_unit = en.unit >= 0 && en.unit < static_cast<int>(e.group.units.size());
      const bool has_channel = en.channel >= 0 && en.channel < e.group.h.rows();
      t.rows.push_back({e.name, rp.name, state, k, taken_k, taken_s, en.name,
                        has_unit ? std::to_string(en.unit + 1) : "",
                        has_unit ? e.group.units[static_cast<std::size_t>(en.unit)].name : "",
                        has_channel ? std::to_string(en.channel + 1) : "", has_channel ? channel_name(e.group, en.channel) : "",
                        fmt("%.9g", en.value), fmt("%.9g", en.sigma)});
    }
  }
  return t;
}

std::string real_retime_markdown(const config::ExperimentConfig& e, const RealResult& r) {
  const RetimeSpec& s = *e.retime;
  std::string md = "### Units on their own clocks (`retime:`)\n\n";
  std::string rates;
  if (!s.rates_hz.empty()) {
    for (double x : s.rates_hz) rates += (rates.empty() ? "" : ", ") + fmt("%g", x);
    rates = "uniform over {" + rates + "} Hz";
  } else {
    rates = "log-uniform in [" + fmt("%g", s.rate_min_hz) + ", " + fmt("%g", s.rate_max_hz) + "] Hz";
  }
  md += "Per run and unit: rate " + rates + ", phase uniform in one period, clock drift uniform in +-" +
        fmt("%g", s.drift_ppm) + " ppm, FIFO bursts of " +
        (s.burst_min == s.burst_max ? std::to_string(s.burst_min) : std::to_string(s.burst_min) + "-" + std::to_string(s.burst_max)) +
        " samples delivered " + fmt("%g", s.delivery_ms) + " ms after the last of them; per sample: stamp jitter uniform in +-" +
        fmt("%g", s.jitter_ms) + " ms, dropped with p = " + fmt("%g", s.drop_probability) + ", " + fmt("%g", s.late_ms) +
        " ms late with p = " + fmt("%g", s.late_probability) + ", followed by a bad sample (repeated, backward or far-future "
        "stamp, NaN or Inf) with p = " + fmt("%g", s.bad_sample_probability) +
        ". Each unit's samples are the recording interpolated at its own instants, resampled onto the group's " +
        fmt("%g", e.group.sample_rate_hz) + " Hz grid by its UnitRetimer (max gap " + fmt("%g", s.max_gap_ms) +
        " ms, future tolerance " + fmt("%g", s.future_tolerance_ms) + " ms).";
  const long replays = r.retime.units.empty() ? 0 : r.retime.units.front().replays;
  md += " Totals over the " + std::to_string(replays) + " distinct re-timed replays (every value of a sweep sees the same).\n\n";
  md += "| unit | rates drawn (Hz) | samples | dropped | no row in the recording | late | bad injected | rejected: repeated / "
        "backward / future / NaN / Inf | rejected beyond the injected | grid epochs produced | absent epochs (% of grid) | in gaps > max gap | rms change vs the recording (" +
        std::string(config::unit_of(config::quantity_of(e.group))) + ") |\n";
  md += "|---|---|---:|---:|---:|---:|---:|---|---:|---:|---|---:|---:|\n";
  RetimeUnitTotals all;
  all.unit = "**all**";
  for (const auto& t : r.retime.units) {
    const RetimerCounters& c = t.retimer;
    md += "| " + t.unit + " | " + fmt("%.0f", t.rate_min_hz) + "-" + fmt("%.0f", t.rate_max_hz) + " | " + std::to_string(t.samples) +
          " | " + std::to_string(t.dropped) + " | " + std::to_string(t.not_recorded) + " | " + std::to_string(t.late) + " | " +
          std::to_string(t.bad_injected) + " | " + std::to_string(c.repeated) + " / " + std::to_string(c.backward) + " / " +
          std::to_string(c.future) + " / " + std::to_string(c.nan) + " / " + std::to_string(c.inf) + " | " +
          std::to_string(c.rejected() - t.bad_injected) + " | " + std::to_string(c.epochs) + " | " +
          std::to_string(t.absent_epochs) + " (" + fmt("%.3f", pct(t.absent_epochs, t.grid_epochs)) + ") | " +
          std::to_string(c.gap_epochs) + " | " +
          fmt("%.3f", t.change_n > 0 ? std::sqrt(t.change_sq_sum / static_cast<double>(t.change_n)) : std::nan("")) + " |\n";
    all.samples += t.samples;
    all.bad_injected += t.bad_injected;
    all.retimer.accepted += c.accepted;
    all.retimer.repeated += c.repeated;
    all.retimer.backward += c.backward;
    all.retimer.future += c.future;
    all.retimer.nan += c.nan;
    all.retimer.inf += c.inf;
    all.absent_epochs += t.absent_epochs;
    all.grid_epochs += t.grid_epochs;
  }
  md += "\nBad samples rejected by the retimers: " + std::to_string(all.retimer.rejected()) + " (" +
        std::to_string(all.bad_injected) + " injected; the rest are real samples whose stamp was not after the last one "
        "taken: late deliveries, and stamps crossed by the jitter on fast units); accepted " +
        std::to_string(all.retimer.accepted) + " of " + std::to_string(all.samples + all.bad_injected) +
        " delivered. Grid epochs a unit was absent: " + std::to_string(all.absent_epochs) + " of " +
        std::to_string(all.grid_epochs) + " (" + fmt("%.3f", pct(all.absent_epochs, all.grid_epochs)) + " %).\n";
  if (!r.recording_bad.empty()) {
    md += "\nThe recordings' own bad samples (left out by the loader before the re-timing, their instants then "
          "interpolated across like a dropped sample):";
    for (std::size_t u = 0; u < r.recording_bad.size(); ++u) {
      const RecordingBadTotals& b = r.recording_bad[u];
      md += std::string(u ? ";" : "") + " " + b.unit + " " + std::to_string(b.non_finite) + " non-finite, " +
            std::to_string(b.time_not_after) + " time not after the last";
    }
    md += ".\n";
  }
  return md;
}

std::string real_timing(const RealResult& r) {
  const double factor = r.wall_s > 0.0 ? r.data_s / r.wall_s : std::nan("");
  const double per_cpu = r.cpu_s > 0.0 ? r.data_s / r.cpu_s : std::nan("");
  char b[400];
  std::snprintf(b, sizeof b,
                "Elapsed %.2f s on %d thread(s) (%.2f s of CPU): %ld replay(s), %.1f s of data replayed; real-time factor "
                "%.0fx per thread (%.0fx in all), %.0fx per CPU second.",
                r.wall_s, r.threads, r.cpu_s, r.trials, r.data_s, factor / r.threads, factor, per_cpu);
  return b;
}

}  // namespace fdi::mc
