#include "real_runner.hpp"
#include "csv.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "commands.hpp"
#include "fdi/sim_config/fault_config.hpp"
#include "fdi/model/error.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/recording/recording_io.hpp"
#include "real_tables.hpp"

namespace fdi::mc {

namespace {

std::vector<double> sweep_values(const config::ExperimentConfig& e) {
  return e.sweep_values.empty() ? std::vector<double>{std::nan("")} : e.sweep_values;
}

}  // namespace

/// A ConfigError at "file:line" (a RecordingRef's or the fault entry's source).
[[noreturn]] void fail_at(const std::string& source, const std::string& key, const std::string& message) {
  const auto colon = source.rfind(':');
  const int line = colon != std::string::npos ? std::atoi(source.c_str() + colon + 1) : 0;
  throw config::ConfigError(colon != std::string::npos ? source.substr(0, colon) : source, line, key, message);
}

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

FittingRecordings load_fitting_recordings(const std::vector<recording::RecordingRef>& refs, const GroupModel& group,
                                          const RecordingFaultPlan* window, const std::string& fault_source,
                                          const std::string& top_key, int threads) {
  std::vector<Recording> all(refs.size());
  std::vector<std::string> too_short(refs.size());  // the reason, or "" when it fits
  run_jobs(static_cast<long>(all.size()), threads, {}, [&](long j) {
    const recording::RecordingRef& ref = refs[static_cast<std::size_t>(j)];
    Recording r = recording::load_recording(ref.format, ref.path, config::quantity_of(group));
    try {
      check_recording_fits(group, r);
    } catch (const ModelError& err) {
      fail_at(ref.source, top_key + ".recordings", std::string(err.what()) + " (" + ref.path + ")");
    }
    if (window && !(r.duration_s() - window->onset_end_margin_s >= window->onset_start_s))
      too_short[static_cast<std::size_t>(j)] = "lasts " + fmt_seconds(r.duration_s()) + ", too short for onsets from " +
                                               fmt_seconds(window->onset_start_s) + " to " +
                                               fmt_seconds(window->onset_end_margin_s) + " before its end";
    all[static_cast<std::size_t>(j)] = std::move(r);
  });
  FittingRecordings out;
  for (std::size_t j = 0; j < all.size(); ++j) {
    if (too_short[j].empty()) out.recordings.push_back(std::move(all[j]));
    else out.skipped.push_back({all[j].name, refs[j].path, too_short[j]});
  }
  if (out.recordings.empty() && !out.skipped.empty()) {
    const SkippedRecording& first = out.skipped.front();
    fail_at(fault_source, top_key + ".fault.onset_window_s",
            "recording '" + first.name + "' (" + first.path + ") " + first.reason +
                (out.skipped.size() > 1 ? ", and so is every other of the " + std::to_string(out.skipped.size()) : "") +
                ": nothing to run");
  }
  return out;
}

FittingRecordings load_experiment_recordings(const config::ExperimentConfig& e, int threads) {
  return load_fitting_recordings(e.recordings, e.group, e.recording_fault ? &*e.recording_fault : nullptr, e.fault_source,
                                 "experiment", threads);
}

std::string skipped_lines(const std::vector<SkippedRecording>& skipped, const std::string& indent) {
  std::string s;
  for (const auto& k : skipped) s += indent + "skipped recording '" + k.name + "' (" + k.path + "): " + k.reason + "\n";
  return s;
}

RealResult run_real_experiment(const config::ExperimentConfig& e, const std::vector<Recording>& recs,
                               const StrategyFactory& factory, const RealRunSettings& s, const ProgressFn& progress) {
  if (!e.real_data()) throw std::invalid_argument("experiment '" + e.name + "' has no recordings");
  const bool isolation = e.protocol == config::Protocol::isolation;
  if (isolation && !e.recording_fault) throw std::invalid_argument("experiment '" + e.name + "' has no fault");
  auto make = [&]() -> std::unique_ptr<IsolationStrategy> { return factory ? factory() : nullptr; };
  const auto n_rec = static_cast<long>(recs.size());
  const bool replays = !isolation || s.fault_free_replays;
  const std::vector<double> values = sweep_values(e);
  const auto n_val = static_cast<long>(values.size());
  const long runs = isolation ? s.runs_per_recording : 0;
  const long n_replay = replays ? n_rec : 0;
  const long total = n_replay + n_val * n_rec * runs;

  RealResult res;
  res.threads = std::max(1, s.threads);
  res.recordings = n_rec;
  for (const auto& r : recs) res.recorded_s += r.duration_s();
  res.replays.resize(static_cast<std::size_t>(n_replay));
  std::vector<RecordingOutcome> outcomes(static_cast<std::size_t>(n_val * n_rec * runs));
  std::vector<double> replayed_s(static_cast<std::size_t>(total), 0.0);
  // Re-timing: each job replays its recording with every unit on its own clock, drawn from the
  // run's seed (retime_recording), so run r of recording j is re-timed alike for every value.
  const bool retimed = e.retime.has_value();
  std::vector<RetimeReport> retime_reports(static_cast<std::size_t>(retimed ? total : 0));
  auto replayed = [&](long job, const Recording& r, std::uint64_t run_seed) -> Recording {
    return retime_recording(r, e.group.sample_rate_hz, *e.retime, retime_seed(run_seed),
                            &retime_reports[static_cast<std::size_t>(job)]);
  };

  const double start = monotonic_seconds();
  const double cpu_start = process_cpu_seconds();
  run_jobs(total, s.threads, progress, [&](long job) {
    if (job < n_replay) {  // fault-free: as it is, to the end, with its calibration report
      const Recording& r = recs[static_cast<std::size_t>(job)];
      RecordingTrialOptions opt;
      opt.stop_at_first_isolation = false;
      opt.capture_calibration = true;
      RecordingReplay& rp = res.replays[static_cast<std::size_t>(job)];
      rp.name = r.name;
      rp.source = r.source;
      rp.duration_s = r.duration_s();
      const std::uint64_t seed = recording_run_seed(s.seed, static_cast<std::uint64_t>(job), 0);
      rp.outcome = retimed ? run_recording_trial(e.group, replayed(job, r, seed), make(), std::nullopt, seed, opt)
                           : run_recording_trial(e.group, r, make(), std::nullopt, seed, opt);
      replayed_s[static_cast<std::size_t>(job)] = static_cast<double>(rp.outcome.epochs) / r.sample_rate_hz;
      return;
    }
    const long i = job - n_replay;  // value-major: value v, recording j, run r
    const long v = i / (n_rec * runs);
    const long j = (i / runs) % n_rec;
    const long r = i % runs;
    const Recording& rec = recs[static_cast<std::size_t>(j)];
    const std::uint64_t seed = recording_run_seed(s.seed, static_cast<std::uint64_t>(j), static_cast<std::uint64_t>(r));
    RecordingFault f = draw_recording_fault(*e.recording_fault, rec.units, rec.duration_s(), seed);
    if (!e.sweep_parameter.empty()) config::set_fault_parameter(f.spec, e.sweep_parameter, values[static_cast<std::size_t>(v)]);
    RecordingOutcome& o = outcomes[static_cast<std::size_t>(i)];
    o = retimed ? run_recording_trial(e.group, replayed(job, rec, seed), make(), f, seed)
                : run_recording_trial(e.group, rec, make(), f, seed);
    replayed_s[static_cast<std::size_t>(job)] = static_cast<double>(o.epochs) / rec.sample_rate_hz;
  });
  res.wall_s = monotonic_seconds() - start;
  res.cpu_s = process_cpu_seconds() - cpu_start;
  res.trials = total;
  for (double d : replayed_s) res.data_s += d;

  // The recordings' own bad samples, per unit.
  res.recording_bad.resize(e.group.units.size());
  for (std::size_t u = 0; u < res.recording_bad.size(); ++u) res.recording_bad[u].unit = e.group.units[u].name;
  for (const auto& r : recs)
    for (std::size_t u = 0; u < r.report.size() && u < res.recording_bad.size(); ++u) {
      RecordingBadTotals& b = res.recording_bad[u];
      b.rows += r.report[u].rows;
      b.non_finite += r.report[u].non_finite;
      b.time_not_after += r.report[u].time_not_after;
      b.dropped += r.report[u].dropped;
    }
  if (retimed) {
    // Each distinct re-timing once: the replays of a false-alarm run, else the first value's runs
    // (a fault-free replay of recording j is re-timed as its run 0).
    res.retime.on = true;
    res.retime.units.resize(e.group.units.size());
    for (std::size_t u = 0; u < res.retime.units.size(); ++u) res.retime.units[u].unit = e.group.units[u].name;
    const long from = isolation ? n_replay : 0;
    const long to = isolation ? n_replay + n_rec * runs : n_replay;
    for (long job = from; job < to; ++job) {
      const RetimeReport& rr = retime_reports[static_cast<std::size_t>(job)];
      const long j = isolation ? ((job - n_replay) / runs) % n_rec : job;
      const long grid = recs[static_cast<std::size_t>(j)].epochs;
      for (std::size_t u = 0; u < rr.units.size() && u < res.retime.units.size(); ++u) {
        const UnitRetimeReport& x = rr.units[u];
        RetimeUnitTotals& t = res.retime.units[u];
        if (t.replays == 0 || x.clock.rate_hz < t.rate_min_hz) t.rate_min_hz = x.clock.rate_hz;
        if (t.replays == 0 || x.clock.rate_hz > t.rate_max_hz) t.rate_max_hz = x.clock.rate_hz;
        t.burst_max = std::max<long>(t.burst_max, x.clock.burst);
        ++t.replays;
        t.samples += x.samples;
        t.dropped += x.dropped;
        t.not_recorded += x.not_recorded;
        t.late += x.late;
        t.bad_injected += x.bad_injected;
        t.retimer.accepted += x.retimer.accepted;
        t.retimer.nan += x.retimer.nan;
        t.retimer.inf += x.retimer.inf;
        t.retimer.repeated += x.retimer.repeated;
        t.retimer.backward += x.retimer.backward;
        t.retimer.future += x.retimer.future;
        t.retimer.epochs += x.retimer.epochs;
        t.retimer.gap_epochs += x.retimer.gap_epochs;
        t.absent_epochs += x.absent_epochs;
        t.grid_epochs += grid;
        t.change_sq_sum += x.change_sq_sum;
        t.change_n += x.change_n;
      }
    }
  }

  const double dt = e.group.dt_s();
  for (long v = 0; v < (isolation ? n_val : 0); ++v) {
    RealIsolationRow row;
    row.value = values[static_cast<std::size_t>(v)];
    for (long i = v * n_rec * runs; i < (v + 1) * n_rec * runs; ++i) {
      const RecordingOutcome& o = outcomes[static_cast<std::size_t>(i)];
      ++row.runs;
      if (o.correct) {
        ++row.correct;
        row.delays_s.push_back(detection_delay_s(o.isolate_k, o.onset_k, dt));
      } else if (o.wrong()) {
        ++row.wrong;
        if (o.wrong_with_target) ++row.wrong_with_target;
      } else {
        ++row.missed;
      }
      if (o.false_alarm) ++row.false_alarms;
      if (o.strategy_error) ++row.strategy_errors;
    }
    std::sort(row.delays_s.begin(), row.delays_s.end());
    res.rows.push_back(std::move(row));
  }
  return res;
}


int cmd_run_real(const Options& o, const config::ExperimentConfig& e) {
  if (o.runs_given && e.protocol == config::Protocol::false_alarm)
    throw UsageError("--runs: a false-alarm experiment on recordings replays each recording once");
  RealRunSettings s;
  s.runs_per_recording = o.runs_given ? o.runs : e.runs_per_recording;
  s.seed = o.seed_given ? o.seed : e.seed;
  s.threads = o.threads;
  s.fault_free_replays = !o.calibration_out.empty();
  // a strategy that cannot be made fails before the recordings are read
  const StrategyFactory factory = e.group.isolation.plugin.empty() ? StrategyFactory{} : make_strategy_factory(e.group);
  const double t0 = monotonic_seconds();
  const FittingRecordings loaded = load_experiment_recordings(e, o.threads);
  const std::vector<Recording>& recs = loaded.recordings;
  if (!o.quiet) {
    std::fprintf(stderr, "experiment %s: %zu recording(s), %.1f min of data, loaded in %.2f s%s\n", e.name.c_str(),
                 recs.size(), [&] {
                   double d = 0.0;
                   for (const auto& r : recs) d += r.duration_s();
                   return d / 60.0;
                 }(), monotonic_seconds() - t0,
                 loaded.skipped.empty() ? "" : ("; " + std::to_string(loaded.skipped.size()) + " skipped").c_str());
    std::fputs(skipped_lines(loaded.skipped, "  ").c_str(), stderr);
  }
  ProgressBar bar("experiment " + e.name);
  RealResult res = run_real_experiment(e, recs, factory, s, std::ref(bar));
  res.skipped = loaded.skipped;
  bar.finish();
  const bool isolation = e.protocol == config::Protocol::isolation;
  std::string md = isolation ? real_isolation_markdown(e, res, s) : real_false_alarm_markdown(e, res, s);
  if (e.retime) md += "\n" + real_retime_markdown(e, res);
  md += "\n" + real_timing(res) + "\n";
  std::fwrite(md.data(), 1, md.size(), stdout);
  std::fflush(stdout);
  if (!o.out.empty()) write_text_file(o.out, (isolation ? real_isolation_csv(e, res) : real_false_alarm_csv(e, res)).to_string());
  if (!o.calibration_out.empty()) write_text_file(o.calibration_out, real_calibration_csv(e, res).to_string());
  return 0;
}

}  // namespace fdi::mc
