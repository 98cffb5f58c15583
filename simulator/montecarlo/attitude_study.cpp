// The attitude study: the fault-free replays, the fault runs and what each estimator's attitude
// loses to the fault (attitude_study.hpp). Tables: attitude_report.cpp; figures:
// attitude_plots.cpp; the command: attitude_commands.cpp.
#include "attitude_study.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "attitude_detail.hpp"
#include "real_runner.hpp"

namespace fdi::mc {

using attitude_detail::CleanReplay;
using attitude_detail::CostTracker;
using attitude_detail::kNaN;
using attitude_detail::replay_clean;

const char* estimator_label(int e) {
  switch (e) {
    case kFaultyUnit: return "(a) faulty unit alone";
    case kPlainMean: return "(b) plain mean of the units";
    case kService: return "(c) service's recovered rate";
  }
  return "?";
}

namespace attitude_detail {

CleanReplay replay_clean(const GroupModel& g, const Recording& rec, const StrategyFactory& factory, std::uint64_t seed) {
  CleanReplay c;
  c.estimate.assign(static_cast<std::size_t>(rec.epochs), Eigen::Vector3d::Zero());
  RecordingTrialOptions opt;
  opt.stop_at_first_isolation = false;
  opt.capture_calibration = true;
  opt.on_epoch = [&](long k, const double*, const double*, const std::uint8_t*, const PipelineOutput& out) {
    c.estimate[static_cast<std::size_t>(k)] = out.estimate_deg_s;
  };
  c.outcome = run_recording_trial(g, rec, factory ? factory() : nullptr, std::nullopt, seed, opt);
  return c;
}

}  // namespace attitude_detail

namespace {

/// The first `epochs` epochs of r: a run needs its onset plus the horizon, no more.
Recording head_of(const Recording& r, long epochs) {
  Recording h;
  h.name = r.name;
  h.source = r.source;
  h.sample_rate_hz = r.sample_rate_hz;
  h.units = r.units;
  h.unit_names = r.unit_names;
  h.report = r.report;
  h.epochs = epochs;
  const auto cells = static_cast<std::size_t>(epochs) * static_cast<std::size_t>(r.units);
  h.rate_deg_s.assign(r.rate_deg_s.begin(), r.rate_deg_s.begin() + static_cast<long>(cells * 3));
  h.present.assign(r.present.begin(), r.present.begin() + static_cast<long>(cells));
  return h;
}

/// Each channel's bias relative to the array (calibration entries "bias_deg_s"); throws when
/// the report lacks one.
std::vector<double> biases_from(const CalibrationReport& rep, int channels, const std::string& plugin,
                                const std::string& recording) {
  std::vector<double> b(static_cast<std::size_t>(channels), kNaN);
  for (const auto& e : rep.entries)
    if (e.name == "bias_deg_s" && e.channel >= 0 && e.channel < channels) b[static_cast<std::size_t>(e.channel)] = e.value;
  for (int c = 0; c < channels; ++c)
    if (std::isnan(b[static_cast<std::size_t>(c)]))
      throw std::runtime_error("recording '" + recording + "': the strategy '" + plugin +
                               "' reported no bias_deg_s for channel " + std::to_string(c + 1) +
                               " at the end of its calibration; the bias-corrected mean (d) needs every channel's");
  return b;
}

}  // namespace

AttitudeResult run_attitude_study(const config::AttitudeStudy& s, const std::vector<Recording>& recs,
                                  const StrategyFactory& factory, int threads, const ProgressFn& progress) {
  const GroupModel& g = s.group;
  const double dt = g.dt_s();
  const auto n_rec = static_cast<long>(recs.size());
  const long runs = s.runs_per_recording;
  const auto n_mag = static_cast<long>(s.magnitudes_deg_s.size());
  const int channels = static_cast<int>(g.h.rows());
  AttitudeResult res;
  res.dt_s = dt;
  res.horizon_n = std::lround(s.horizon_s / dt);
  res.threads = std::max(1, threads);
  std::vector<long> drop_n;
  for (double d : s.isolation_delays_s) drop_n.push_back(std::max(1L, std::lround(d / dt)));
  for (const auto& r : recs) {
    res.recordings.push_back(r.name);
    res.durations_s.push_back(r.duration_s());
  }

  const double wall0 = monotonic_seconds();
  const double cpu0 = process_cpu_seconds();
  // 1: each recording once without a fault: the service's twin estimate, the biases
  std::vector<CleanReplay> clean(static_cast<std::size_t>(n_rec));
  std::vector<std::vector<double>> bias(static_cast<std::size_t>(n_rec));
  const long total = n_rec + n_mag * n_rec * runs;
  long done_before = 0;
  auto phase_progress = [&](long done, long) {
    if (progress) progress(done_before + done, total);
  };
  run_jobs(n_rec, threads, phase_progress, [&](long j) {
    const auto ju = static_cast<std::size_t>(j);
    clean[ju] = replay_clean(g, recs[ju], factory, recording_run_seed(s.seed, static_cast<std::uint64_t>(j), 0));
    if (!clean[ju].outcome.has_calibration)
      throw std::runtime_error("recording '" + recs[ju].name + "': the strategy '" + g.isolation.plugin +
                               "' gave no calibration report; the bias-corrected mean (d) needs its relative biases");
    bias[ju] = biases_from(clean[ju].outcome.calibration, channels, g.isolation.plugin, recs[ju].name);
  });
  done_before = n_rec;
  for (long j = 0; j < n_rec; ++j) {
    res.clean_isolated.push_back(clean[static_cast<std::size_t>(j)].outcome.isolated);
    res.data_s += recs[static_cast<std::size_t>(j)].duration_s();
  }

  // 2: the fault runs, magnitude-major; run r of recording j has the same unit, axis and onset
  // at every magnitude (common random numbers)
  res.runs.resize(static_cast<std::size_t>(n_mag * n_rec * runs));
  const long n = res.horizon_n;
  run_jobs(n_mag * n_rec * runs, threads, phase_progress, [&](long i) {
    const long m = i / (n_rec * runs);
    const long j = (i / runs) % n_rec;
    const long r = i % runs;
    const Recording& rec = recs[static_cast<std::size_t>(j)];
    const std::uint64_t seed = recording_run_seed(s.seed, static_cast<std::uint64_t>(j), static_cast<std::uint64_t>(r));
    AttitudeRun& run = res.runs[static_cast<std::size_t>(i)];
    run.recording = static_cast<int>(j);
    run.run = static_cast<int>(r);
    run.fault = draw_recording_fault(s.fault, rec.units, rec.duration_s(), seed);
    run.fault.spec.magnitude_deg_s = s.magnitudes_deg_s[static_cast<std::size_t>(m)];
    run.onset_k = onset_index(run.fault.spec.onset_s, dt);
    const long end = run.onset_k + n;
    if (end > rec.epochs)  // the config leaves the horizon and a sample after every onset
      throw std::logic_error("run " + std::to_string(r + 1) + " of '" + rec.name + "': onset + horizon past the end");
    const Recording head = head_of(rec, end);
    const CleanReplay& twin = clean[static_cast<std::size_t>(j)];
    CostTracker t(g, run.fault.unit, bias[static_cast<std::size_t>(j)], drop_n, dt);
    for (auto& e : run.error_deg) e.assign(static_cast<std::size_t>(n + 1), 0.0F);
    RecordingTrialOptions opt;
    opt.stop_at_first_isolation = false;  // the service's estimate to the horizon
    opt.on_epoch = [&](long k, const double* raw, const double* cl, const std::uint8_t* present, const PipelineOutput& out) {
      if (k < run.onset_k) {
        t.hold(raw, cl, present);
        return;
      }
      t.step(raw, cl, present, out.estimate_deg_s, twin.estimate[static_cast<std::size_t>(k)]);
      const auto step = static_cast<std::size_t>(t.steps());
      for (int e = 0; e < kAttitudeEstimators; ++e)
        run.error_deg[static_cast<std::size_t>(e)][step] = static_cast<float>(t.error_deg(e));
    };
    const RecordingOutcome o = run_recording_trial(g, head, factory ? factory() : nullptr, run.fault, seed, opt);
    run.isolate_k = o.isolate_k >= run.onset_k ? o.isolate_k : -1;
    run.correct = o.correct;
    run.false_alarm = o.false_alarm;
    run.first_isolated = o.first_isolated;
    for (std::size_t d = 0; d < drop_n.size(); ++d) {
      run.drop_deg.push_back(t.drop_deg(d));
      run.drop_vs_all_deg.push_back(t.drop_vs_all_deg(d));
      run.turned_deg.push_back(t.turned_before_drop_deg(d));
    }
  });
  for (const auto& run : res.runs) res.data_s += static_cast<double>(run.onset_k + n) * dt;
  res.replays = total;
  res.wall_s = monotonic_seconds() - wall0;
  res.cpu_s = process_cpu_seconds() - cpu0;
  return res;
}

}  // namespace fdi::mc
