#include "attitude_study.hpp"
#include "csv.hpp"
#include "real_runner.hpp"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "commands.hpp"
#include "fdi/model/error.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/simulation/attitude.hpp"
#include "gnuplot.hpp"

namespace fdi::mc {

const char* estimator_label(int e) {
  switch (e) {
    case kFaultyUnit: return "(a) faulty unit alone";
    case kPlainMean: return "(b) plain mean of the units";
    case kService: return "(c) service's recovered rate";
  }
  return "?";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();



std::string num(const char* f, double v) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
/// An angle (deg) with as many digits as it needs.
std::string deg(double v) { return num(std::abs(v) < 0.1 ? "%.3f" : std::abs(v) < 10.0 ? "%.2f" : "%.1f", v); }

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double max_of(const std::vector<double>& v) {
  double m = kNaN;
  for (double x : v)
    if (!std::isnan(x) && (std::isnan(m) || x > m)) m = x;
  return m;
}

const char* axis_name(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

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

/// The attitude of each estimator and of its clean twin, integrated from the onset.
class CostTracker {
 public:
  CostTracker(const GroupModel& g, int unit, std::vector<double> bias, std::vector<long> drop_n, double dt)
      : unit_(unit), bias_(std::move(bias)), drop_n_(std::move(drop_n)), all_(dt) {
    for (const auto& u : g.units) first_.push_back(u.first_channel);
    const std::size_t n = static_cast<std::size_t>(g.h.rows());
    held_raw_.assign(n, 0.0);
    held_clean_.assign(n, 0.0);
    if (bias_.empty()) bias_.assign(n, 0.0);
    for (int e = 0; e < kAttitudeEstimators; ++e) {
      faulty_.emplace_back(dt);
      clean_.emplace_back(dt);
    }
    for (std::size_t i = 0; i < drop_n_.size(); ++i) {
      drop_faulty_.emplace_back(dt);
      drop_clean_.emplace_back(dt);
    }
    drop_at_.assign(drop_n_.size(), Eigen::Quaterniond::Identity());
  }

  /// Every epoch before the onset: a unit without a sample later keeps its last value.
  void hold(const double* raw, const double* clean, const std::uint8_t* present) {
    for (std::size_t c = 0; c < held_raw_.size(); ++c)
      if (present[c]) {
        held_raw_[c] = raw[c];
        held_clean_[c] = clean[c];
      }
  }

  /// One epoch from the onset on: the channel values fed to the service (faulty), the same
  /// without the fault, the present flags, and the service's estimate in the faulty and in
  /// the fault-free replay.
  void step(const double* raw, const double* clean, const std::uint8_t* present, const Eigen::Vector3d& est,
            const Eigen::Vector3d& est_clean) {
    hold(raw, clean, present);
    const int u = unit_;
    const auto c0 = static_cast<std::size_t>(first_[static_cast<std::size_t>(u)]);
    faulty_[kFaultyUnit].step(Eigen::Vector3d(held_raw_[c0], held_raw_[c0 + 1], held_raw_[c0 + 2]));
    clean_[kFaultyUnit].step(Eigen::Vector3d(held_clean_[c0], held_clean_[c0 + 1], held_clean_[c0 + 2]));
    faulty_[kPlainMean].step(mean(raw, present, false, -1, last_mean_raw_));
    clean_[kPlainMean].step(mean(clean, present, false, -1, last_mean_clean_));
    faulty_[kService].step(est);
    clean_[kService].step(est_clean);
    if (!drop_n_.empty()) {
      const Eigen::Vector3d all_f = mean(raw, present, true, -1, last_corr_raw_);
      const Eigen::Vector3d all_c = mean(clean, present, true, -1, last_corr_clean_);
      Eigen::Vector3d rest_f, rest_c;
      bool rest = false;
      for (std::size_t i = 0; i < drop_n_.size(); ++i) {
        if (n_ < drop_n_[i]) {
          drop_faulty_[i].step(all_f);
          drop_clean_[i].step(all_c);
          continue;
        }
        if (!rest) {
          rest_f = mean(raw, present, true, u, last_rest_raw_);
          rest_c = mean(clean, present, true, u, last_rest_clean_);
          rest = true;
        }
        drop_faulty_[i].step(rest_f);
        drop_clean_[i].step(rest_c);
      }
      all_.step(all_c);
    }
    ++n_;
    for (std::size_t i = 0; i < drop_n_.size(); ++i)
      if (n_ == drop_n_[i]) drop_at_[i] = drop_clean_[i].attitude();
  }

  long steps() const { return n_; }
  double error_deg(int e) const {
    return attitude_angle_deg(clean_[static_cast<std::size_t>(e)].attitude(), faulty_[static_cast<std::size_t>(e)].attitude());
  }
  double drop_deg(std::size_t i) const { return attitude_angle_deg(drop_clean_[i].attitude(), drop_faulty_[i].attitude()); }
  double drop_vs_all_deg(std::size_t i) const { return attitude_angle_deg(all_.attitude(), drop_faulty_[i].attitude()); }

 private:
  /// Mean over the units that have a sample (bias-corrected or not, one unit left out or
  /// not); no unit at all: the last mean.
  Eigen::Vector3d mean(const double* v, const std::uint8_t* present, bool corrected, int skip, Eigen::Vector3d& last) const {
    for (int a = 0; a < 3; ++a) {
      double sum = 0.0;
      int count = 0;
      for (std::size_t u = 0; u < first_.size(); ++u) {
        if (static_cast<int>(u) == skip) continue;
        const auto c = static_cast<std::size_t>(first_[u] + a);
        if (!present[c]) continue;
        sum += corrected ? v[c] - bias_[c] : v[c];
        ++count;
      }
      if (count > 0) last(a) = sum / count;
    }
    return last;
  }

  int unit_;
  std::vector<int> first_;
  std::vector<double> bias_;
  std::vector<long> drop_n_;
  std::vector<double> held_raw_, held_clean_;
  Eigen::Vector3d last_mean_raw_ = Eigen::Vector3d::Zero(), last_mean_clean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_corr_raw_ = Eigen::Vector3d::Zero(), last_corr_clean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_rest_raw_ = Eigen::Vector3d::Zero(), last_rest_clean_ = Eigen::Vector3d::Zero();
  std::vector<AttitudeIntegrator> faulty_, clean_, drop_faulty_, drop_clean_;
  AttitudeIntegrator all_;  // the clean bias-corrected mean of every unit
  std::vector<Eigen::Quaterniond> drop_at_;
  long n_ = 0;

 public:
  /// How far the body turned from the onset to drop i (the clean twin's attitude then).
  double turned_before_drop_deg(std::size_t i) const {
    return attitude_angle_deg(Eigen::Quaterniond::Identity(), drop_at_[i]);
  }
};

/// A fault-free replay of a whole recording: the service's estimate at every epoch, the
/// calibration report, what it isolated.
struct CleanReplay {
  std::vector<Eigen::Vector3d> estimate;
  RecordingOutcome outcome;
};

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

namespace {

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

/// Median (over runs) of error / (M x d) in the ratio check of (d): near 1/4 when one unit of
/// four carries the step for d seconds and the body barely turns meanwhile.
constexpr double kRatioLow = 0.2;
constexpr double kRatioHigh = 0.3;

}  // namespace

std::string attitude_markdown(const config::AttitudeStudy& s, const AttitudeResult& r, const std::vector<std::string>& plots) {
  std::ostringstream o;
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
  const auto steps = report_steps(s, r);
  for (std::size_t m = 0; m < s.magnitudes_deg_s.size(); ++m) {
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

  // the fault-free replays should not isolate anything
  long clean_iso = 0;
  for (const auto& c : r.clean_isolated) clean_iso += c.empty() ? 0 : 1;
  o << "\nFault-free replays (the twins of (c)): " << clean_iso << " of " << r.recordings.size()
    << " isolated a channel.\n";
  if (!plots.empty()) {
    o << "\n";
    for (const auto& p : plots) o << "![" << std::filesystem::path(p).stem().string() << "](" << p << ")\n";
  }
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

std::vector<std::string> plot_attitude(const config::AttitudeStudy& s, const AttitudeResult& r, const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string time_png = (fs::path(dir) / (s.name + "_error_vs_time.png")).string();
  const std::string drop_png = (fs::path(dir) / (s.name + "_drop_sweep.png")).string();
  const char* colors[] = {"#d04010", "#1060c0", "#209030", "#8030a0", "#c09000", "#008080"};
  std::ostringstream g;
  g << "set terminal pngcairo size 1100,650 enhanced font 'sans,11'\n";

  // error vs time after the onset, at the plotted magnitude: median (solid) and max (dashed)
  const auto mit = std::find(s.magnitudes_deg_s.begin(), s.magnitudes_deg_s.end(), s.plot_magnitude_deg_s);
  const auto m = static_cast<std::size_t>(mit - s.magnitudes_deg_s.begin());
  const auto runs = runs_of(s, r, m);
  const long every = std::max(1L, std::lround(0.05 / r.dt_s));  // 20 points per second
  g << "$t << EOD\n";
  for (long n = every; n <= r.horizon_n; n += every) {
    g << static_cast<double>(n) * r.dt_s;
    for (int e = 0; e < kAttitudeEstimators; ++e) {
      const auto v = errors_at(runs, e, n);
      g << ' ' << std::max(1e-4, median(v)) << ' ' << std::max(1e-4, max_of(v));
    }
    g << '\n';
  }
  g << "EOD\n";
  const double mag = s.plot_magnitude_deg_s;
  const double units = static_cast<double>(s.group.units.size());
  g << "set output " << gnuplot_output(time_png) << "\n";
  g << "set grid\nset key top left noenhanced\nset logscale y\nset format y '%g'\nset yrange [0.01:*]\n";
  g << "set xlabel 'time after the onset (s)'\nset ylabel 'attitude error vs the fault-free twin (deg)'\n";
  g << "set title " << gnuplot_quote("Step of " + num("%g", mag) + " deg/s on one unit axis, " + std::to_string(runs.size()) +
                                     " runs on " + std::to_string(r.recordings.size()) +
                                     " recorded flights: median (solid) and max (dashed) over the runs")
    << "\n";
  std::vector<double> delays;
  for (const auto* run : runs)
    if (run->correct) delays.push_back(static_cast<double>(run->isolate_k - run->onset_k) * r.dt_s);
  if (const double md = median(delays); !std::isnan(md))
    g << "set arrow 1 from " << md << ", graph 0 to " << md << ", graph 1 nohead lc rgb '#209030' dt 3\n"
      << "set label 1 " << gnuplot_quote(" (c) isolated: median " + num("%.2f", md) + " s") << " at " << md
      << ", graph 0.04 left tc rgb '#209030'\n";
  g << "plot ";
  for (int e = 0; e < kAttitudeEstimators; ++e) {
    const char* c = colors[e];
    g << (e ? ", \\\n  " : "") << "$t using 1:" << 2 + 2 * e << " with lines lw 2 lc rgb '" << c << "' title "
      << gnuplot_quote(estimator_label(e)) << ", \\\n  $t using 1:" << 3 + 2 * e << " with lines lw 1 dt 2 lc rgb '" << c
      << "' notitle";
  }
  g << ", \\\n  " << mag << " * x with lines lw 1 dt 3 lc rgb '#808080' title 'M t', \\\n  " << mag / units
    << " * x with lines lw 1 dt 4 lc rgb '#a0a0a0' title 'M t / " << units << "'\n";

  // (d): error at the horizon vs M x d, every run, log-log, with the 1/units line
  g << "set output " << gnuplot_output(drop_png) << "\n";
  for (std::size_t mi = 0; mi < s.magnitudes_deg_s.size(); ++mi) {
    g << "$d" << mi << " << EOD\n";
    for (const auto* run : runs_of(s, r, mi))
      for (std::size_t d = 0; d < s.isolation_delays_s.size(); ++d)
        g << s.magnitudes_deg_s[mi] * s.isolation_delays_s[d] << ' ' << std::max(1e-4, run->drop_deg[d]) << '\n';
    g << "EOD\n";
  }
  g << "$all << EOD\n";
  for (std::size_t mi = 0; mi < s.magnitudes_deg_s.size(); ++mi)
    for (const auto* run : runs_of(s, r, mi))
      for (std::size_t d = 0; d < s.isolation_delays_s.size(); ++d)
        g << s.magnitudes_deg_s[mi] * s.isolation_delays_s[d] << ' ' << std::max(1e-4, run->drop_vs_all_deg[d]) << '\n';
  g << "EOD\n";
  g << "unset arrow\nunset label\nset key top left noenhanced\nset logscale xy\nset autoscale\nset format x '%g'\nset format y '%g'\n";
  g << "set xlabel 'magnitude x isolation delay, M x d (deg)'\nset ylabel 'attitude error at the horizon (deg)'\n";
  g << "set title " << gnuplot_quote("(d) bias-corrected mean, faulty unit dropped d s after the onset (d = " + [&] {
    std::string l;
    for (double d : s.isolation_delays_s) l += (l.empty() ? "" : ", ") + num("%g", d);
    return l;
  }() + " s): every run at " + num("%g", s.horizon_s) + " s") << "\n";
  g << "plot $all using 1:2 with points pt 6 ps 0.8 lc rgb '#a0a0a0' title 'against the clean mean of all the units'";
  for (std::size_t mi = 0; mi < s.magnitudes_deg_s.size(); ++mi)
    g << ", \\\n  " << "$d" << mi << " using 1:2 with points pt 7 ps 0.6 lc rgb '"
      << colors[mi % (sizeof colors / sizeof *colors)] << "' title " << gnuplot_quote(num("%g deg/s", s.magnitudes_deg_s[mi]) + " (its clean twin)");
  g << ", \\\n  x / " << units << " with lines lw 1 dt 2 lc rgb '#404040' title 'M d / " << units << "'\n";
  run_gnuplot(g.str(), time_png + " and " + drop_png);
  return {time_png, drop_png};
}

// ---------------------------------------------------------------------------------------------
// The command

namespace {



/// The group's calibration_s (0 when it has none).
double calibration_s(const GroupModel& g) {
  const std::string* c = g.isolation.find("calibration_s");
  return c ? std::strtod(c->c_str(), nullptr) : 0.0;
}

int cmd_figure(const AttitudeOptions& o, const config::AttitudeStudy& s, const std::string& dir) {
  namespace fs = std::filesystem;
  const GroupModel& g = s.group;
  const int units = static_cast<int>(g.units.size());
  if (o.unit < 1 || o.unit > units)
    throw UsageError("--unit: the group '" + g.name + "' has units 1 to " + std::to_string(units));
  const int axis = o.axis == "x" ? 0 : o.axis == "y" ? 1 : o.axis == "z" ? 2 : -1;
  if (axis < 0) throw UsageError("--axis: expected x, y or z");
  if (!(o.magnitude_deg_s != 0.0) || !std::isfinite(o.magnitude_deg_s)) throw UsageError("--magnitude: a step of M != 0 deg/s");
  const double cal = calibration_s(g);
  if (!(o.onset_s >= cal))
    throw UsageError("--onset: at or after the strategy's calibration (" + num("%g", cal) +
                     " s): a fault injected while it calibrates would be learnt as normal");
  const std::string png = (fs::path(dir) / "real_flight_step.png").string();
  if (const std::string why = gnuplot_output_problem(png); !why.empty()) throw UsageError("--out-dir: " + why);
  std::error_code ec;
  fs::create_directories(dir, ec);
  const recording::RecordingFormat& format = s.format ? *s.format : s.recordings.front().format;
  const Recording rec = recording::load_recording(format, o.figure);
  check_recording_fits(g, rec);
  if (!(o.onset_s < rec.duration_s()))
    throw UsageError("--onset: the recording '" + rec.name + "' lasts " + num("%.2f", rec.duration_s()) + " s");

  const StrategyFactory factory = make_strategy_factory(g);
  const double dt = g.dt_s();
  RecordingFault f;
  f.spec.type = FaultType::step;
  f.spec.magnitude_deg_s = o.magnitude_deg_s;
  f.spec.onset_s = o.onset_s;
  f.target = FaultTarget::axis;
  f.unit = o.unit - 1;
  f.axis = axis;
  const long onset_k = onset_index(o.onset_s, dt);
  const CleanReplay twin = replay_clean(g, rec, factory, 1);
  CostTracker t(g, f.unit, {}, {}, dt);
  std::vector<std::array<double, 4>> rate(static_cast<std::size_t>(rec.epochs));  // up to 4 units drawn
  std::vector<double> stat(static_cast<std::size_t>(rec.epochs), kNaN), thr(stat), diff(stat);
  std::vector<std::array<double, kAttitudeEstimators>> err(static_cast<std::size_t>(rec.epochs));
  RecordingTrialOptions opt;
  opt.stop_at_first_isolation = false;
  opt.on_epoch = [&](long k, const double* raw, const double* cl, const std::uint8_t* present, const PipelineOutput& out) {
    const auto ku = static_cast<std::size_t>(k);
    double others = 0.0;
    int n_others = 0;
    for (int u = 0; u < units; ++u) {
      const auto c = static_cast<std::size_t>(g.units[static_cast<std::size_t>(u)].first_channel + axis);
      if (u < 4) rate[ku][static_cast<std::size_t>(u)] = present[c] ? raw[c] : kNaN;
      if (u != f.unit && present[c]) {
        others += raw[c];
        ++n_others;
      }
    }
    const auto fc = static_cast<std::size_t>(g.units[static_cast<std::size_t>(f.unit)].first_channel + axis);
    if (present[fc] && n_others) diff[ku] = raw[fc] - others / n_others;
    if (out.ready) {
      stat[ku] = out.statistic_deg_s;
      thr[ku] = out.threshold;
    }
    if (k < onset_k) {
      t.hold(raw, cl, present);
      for (auto& e : err[ku]) e = kNaN;
      return;
    }
    t.step(raw, cl, present, out.estimate_deg_s, twin.estimate[ku]);
    for (int e = 0; e < kAttitudeEstimators; ++e) err[ku][static_cast<std::size_t>(e)] = t.error_deg(e);
  };
  const RecordingOutcome out = run_recording_trial(g, rec, factory(), f, 1, opt);

  // the summary
  const std::string uname = g.units[static_cast<std::size_t>(f.unit)].name;
  std::ostringstream md;
  md << "Flight " << rec.name << " (" << num("%.1f", rec.duration_s()) << " s): a step of " << num("%g", o.magnitude_deg_s)
     << " deg/s on " << uname << " " << o.axis << " from " << num("%.3f", static_cast<double>(onset_k) * dt) << " s. ";
  if (out.isolate_k >= onset_k) {
    std::string ch;
    for (int c : out.first_isolated) ch += (ch.empty() ? "" : ", ") + std::to_string(c + 1);
    md << (out.correct ? "Isolated (correct)" : "Isolated WRONG") << " at " << num("%.3f", static_cast<double>(out.isolate_k) * dt)
       << " s, " << num("%.3f", static_cast<double>(out.isolate_k - onset_k) * dt) << " s after the onset (channel(s) " << ch
       << ").\n";
  } else {
    md << "Not isolated after the onset.\n";
  }
  if (out.false_alarm) md << "An alarm before the onset.\n";
  md << "\n| estimator |";
  std::vector<double> at_s;
  for (double ts : {1.0, 5.0, 10.0, 20.0})
    if (onset_k + std::lround(ts / dt) <= rec.epochs) at_s.push_back(ts);
  for (double ts : at_s) md << " at " << num("%g", ts) << " s |";
  md << " at the end (" << num("%.1f", rec.duration_s() - static_cast<double>(onset_k) * dt) << " s) |\n|---|";
  for (std::size_t i = 0; i <= at_s.size(); ++i) md << "---|";
  md << "\n";
  for (int e = 0; e < kAttitudeEstimators; ++e) {
    md << "| " << estimator_label(e) << " |";
    for (double ts : at_s)
      md << " " << deg(err[static_cast<std::size_t>(onset_k + std::lround(ts / dt) - 1)][static_cast<std::size_t>(e)]) << " |";
    md << " " << deg(err.back()[static_cast<std::size_t>(e)]) << " |\n";
  }
  const std::string text = md.str();
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);

  // the step hides in the vibration (the units differ by 2-10 deg/s rms sample to sample): the
  // difference also averaged over 0.5 s, centred
  std::vector<double> smooth(diff.size(), kNaN);
  {
    const long half = std::max(1L, std::lround(0.25 / dt));
    double sum = 0.0;
    long count = 0;
    const auto len = static_cast<long>(diff.size());
    for (long k = -half; k < len; ++k) {
      const long in = k + half, gone = k - half - 1;
      if (in < len && !std::isnan(diff[static_cast<std::size_t>(in)])) {
        sum += diff[static_cast<std::size_t>(in)];
        ++count;
      }
      if (gone >= 0 && !std::isnan(diff[static_cast<std::size_t>(gone)])) {
        sum -= diff[static_cast<std::size_t>(gone)];
        --count;
      }
      if (k >= 0 && count > 0) smooth[static_cast<std::size_t>(k)] = sum / static_cast<double>(count);
    }
  }

  // the figure: panels sharing the time axis
  std::ostringstream gp;
  gp << "$f << EOD\n";
  auto v = [](double x) { return std::isnan(x) ? std::string("NaN") : num("%.6g", x); };
  for (long k = 0; k < rec.epochs; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    gp << num("%.5f", static_cast<double>(k) * dt);
    for (int u = 0; u < 4; ++u) gp << ' ' << (u < units ? v(rate[ku][static_cast<std::size_t>(u)]) : "NaN");
    gp << ' ' << v(diff[ku]) << ' ' << v(stat[ku] > 0.0 ? stat[ku] : kNaN) << ' ' << v(thr[ku] > 0.0 ? thr[ku] : kNaN);
    gp << ' ' << v(smooth[ku]);
    for (int e = 0; e < kAttitudeEstimators; ++e) {
      const double x = err[ku][static_cast<std::size_t>(e)];
      gp << ' ' << v(std::isnan(x) || x <= 0.0 ? kNaN : x);
    }
    gp << '\n';
  }
  gp << "EOD\n";
  const double onset_t = static_cast<double>(onset_k) * dt;
  const double iso_t = out.isolate_k >= 0 ? static_cast<double>(out.isolate_k) * dt : kNaN;
  gp << "set terminal pngcairo size 1200,1400 enhanced font 'sans,11'\nset output " << gnuplot_output(png) << "\n";
  gp << "set multiplot layout 4,1 title " << gnuplot_quote(
      rec.name + ": a step of " + num("%g", o.magnitude_deg_s) + " deg/s on " + uname + " " + o.axis + " at " +
      num("%g", onset_t) + " s" +
      (std::isnan(iso_t) ? std::string(", not isolated")
                         : ", isolated at " + num("%.2f", iso_t) + " s (+" + num("%.2f", iso_t - onset_t) + " s)"))
     << " noenhanced\n";
  gp << "set grid\nset lmargin 12\nset rmargin 4\nset key top left horizontal noenhanced\nset xrange [0:" << rec.duration_s()
     << "]\n";
  // the onset (grey) and the isolation (red) on every panel
  gp << "set arrow 1 from " << onset_t << ", graph 0 to " << onset_t << ", graph 1 nohead lc rgb '#606060' dt 2 lw 1.5\n";
  if (!std::isnan(iso_t))
    gp << "set arrow 2 from " << iso_t << ", graph 0 to " << iso_t << ", graph 1 nohead lc rgb '#d00000' lw 1.5\n";
  const char* colors[] = {"#1060c0", "#209030", "#8030a0", "#c09000"};
  gp << "set ylabel " << gnuplot_quote("rate " + o.axis + " (deg/s)") << "\nset format x ''\n";
  gp << "plot ";
  std::vector<int> order;
  for (int u = 0; u < std::min(units, 4); ++u)
    if (u != f.unit) order.push_back(u);
  if (f.unit < 4) order.push_back(f.unit);  // on top
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int u = order[i];
    const bool faulty = u == f.unit;
    gp << (i ? ", \\\n  " : "") << "$f using 1:" << 2 + u << " with lines lw " << (faulty ? 1.5 : 1) << " lc rgb '"
       << (faulty ? "#d04010" : colors[u]) << "' title "
       << gnuplot_quote(g.units[static_cast<std::size_t>(u)].name + " " + o.axis + (faulty ? " (faulty)" : ""));
  }
  gp << "\n";
  gp << "set ylabel " << gnuplot_quote(uname + " " + o.axis + " - others' mean (deg/s)") << "\n";
  gp << "plot $f using 1:6 with lines lw 1 lc rgb '#f0a080' title "
     << gnuplot_quote(uname + " " + o.axis + " minus the mean of the other units' " + o.axis) << ", \\\n  $f using 1:9 with lines lw 2 lc rgb '#a02000' title 'the same, 0.5 s average', \\\n  0 with lines lc rgb '#404040' notitle\n";
  gp << "set ylabel 'detection statistic'\nset logscale y\nset format y '%g'\n";
  gp << "plot $f using 1:7 with lines lw 1 lc rgb '#1060c0' title 'statistic (" << g.isolation.plugin
     << ")', \\\n  $f using 1:8 with lines lw 2 dt 2 lc rgb '#d00000' title 'threshold'\n";
  gp << "set ylabel 'attitude error (deg, at most 180)'\nset xlabel 'time (s)'\nset format x '%g'\nset yrange [1e-3:*]\n";
  const char* ecolors[] = {"#d04010", "#1060c0", "#209030"};
  gp << "plot ";
  for (int e = 0; e < kAttitudeEstimators; ++e)
    gp << (e ? ", \\\n  " : "") << "$f using 1:" << 10 + e << " with lines lw 2 lc rgb '" << ecolors[e] << "' title "
       << gnuplot_quote(estimator_label(e));
  gp << "\nunset multiplot\n";
  run_gnuplot(gp.str(), png);
  if (!o.quiet) std::fprintf(stderr, "wrote %s\n", png.c_str());
  return 0;
}

}  // namespace

int cmd_attitude(const AttitudeOptions& o) {
  const config::AttitudeStudy s = config::load_attitude_study(o.file);
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string fig_dir = o.figures_dir.empty() ? o.out_dir : o.figures_dir;
  if (!o.figure.empty()) {
    if (fig_dir.empty()) throw UsageError("--figure writes real_flight_step.png: give --out-dir or --figures-dir");
    return cmd_figure(o, s, fig_dir);
  }
  if (o.unit || !o.axis.empty() || o.magnitude_deg_s != 0.0 || o.onset_s >= 0.0)
    throw UsageError("--unit, --axis, --magnitude and --onset go with --figure");
  namespace fs = std::filesystem;
  if (!fig_dir.empty())
    if (const std::string why = gnuplot_output_problem((fs::path(fig_dir) / (s.name + ".png")).string()); !why.empty())
      throw UsageError("--figures-dir: " + why);
  const StrategyFactory factory = make_strategy_factory(s.group);  // fails before the recordings are read
  const double t0 = monotonic_seconds();
  const std::vector<Recording> recs = load_fitting_recordings(s.recordings, s.group, &s.fault, s.fault_source, "attitude_study", threads);
  if (!o.quiet) {
    double d = 0.0;
    for (const auto& r : recs) d += r.duration_s();
    std::fprintf(stderr, "attitude study %s: %zu recording(s), %.1f min of data, loaded in %.2f s\n", s.name.c_str(),
                 recs.size(), d / 60.0, monotonic_seconds() - t0);
  }
  ProgressBar bar("attitude " + s.name);
  const AttitudeResult res = run_attitude_study(s, recs, factory, threads, o.quiet ? ProgressFn{} : ProgressFn(std::ref(bar)));
  if (!o.quiet) bar.finish();
  std::vector<std::string> plots, links;
  if (!fig_dir.empty()) {
    std::error_code ec;
    fs::create_directories(fig_dir, ec);
    plots = plot_attitude(s, res, fig_dir);
    const fs::path base = fs::absolute(o.out_dir.empty() ? fs::path(".") : fs::path(o.out_dir));
    for (const auto& p : plots) links.push_back(fs::absolute(p).lexically_normal().lexically_relative(base.lexically_normal()).string());
  }
  std::string md = attitude_markdown(s, res, links);
  char timing[512];
  std::snprintf(timing, sizeof timing,
                "\nElapsed %.1f s on %d thread(s) (%.1f s of CPU): %ld replays, %.0f s of data replayed (%.0fx real time "
                "per thread).\n",
                res.wall_s, res.threads, res.cpu_s, res.replays, res.data_s,
                res.wall_s > 0.0 ? res.data_s / res.wall_s / res.threads : 0.0);
  md += timing;
  std::fwrite(md.data(), 1, md.size(), stdout);
  std::fflush(stdout);
  if (!o.out_dir.empty()) {
    write_text_file((fs::path(o.out_dir) / (s.name + ".md")).string(), md);
    write_text_file((fs::path(o.out_dir) / (s.name + "_runs.csv")).string(), attitude_runs_csv(s, res).to_string());
    write_text_file((fs::path(o.out_dir) / (s.name + "_drop.csv")).string(), attitude_drop_csv(s, res).to_string());
  }
  return 0;
}

}  // namespace fdi::mc
