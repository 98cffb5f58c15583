// fdi-bench: per-epoch cost of the FDI core and Monte Carlo throughput.
// A benchmark program, not a test: it prints medians over repetitions; see BENCHMARKS.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fdi/cli.hpp"
#include "fdi/paths.hpp"
#include "fdi/runtime/detection.hpp"
#include "fdi/runtime/filters.hpp"
#include "fdi/model/geometry.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/simulation/rng.hpp"
#include "fdi/simulation/sensor_model.hpp"
#include "fdi/model/units.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/runtime/pipeline.hpp"
#include "fdi/plugin_host.hpp"
#include "runner.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/model/error.hpp"
#include "fdi/simulation/recording_trial.hpp"
#include <optional>
#include "fdi/cli.hpp"
#include "fdi/paths.hpp"

using namespace fdi;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

SensorSpec main_spec() {
  SensorSpec s;
  s.name = "main";
  s.bias_initial_sigma_deg_s = units::deg_h_to_deg_s(0.01);
  s.noise_sigma_deg_s = units::deg_h_to_deg_s(0.01);
  s.bias_rw_sigma_deg_s = units::deg_h_to_deg_s(0.001);
  s.range_deg_s = 343;
  return s;
}

GroupModel group(int n) {
  GroupModel g;
  g.name = n == 4 ? "four_main" : "five_main";
  g.h = n == 4 ? tetrahedral() : class_i_cone(n);
  g.sensors.assign(static_cast<std::size_t>(n), main_spec());
  return g;
}

volatile double g_sink = 0.0;

/// Pre-generated raw samples so that only the measured stage is timed.
std::vector<double> make_samples(int n, long epochs) {
  SensorArray sensors(group(n).h, group(n).sensors, 0.01, 42);
  std::vector<double> raw(static_cast<std::size_t>(n * epochs));
  for (long k = 0; k < epochs; ++k) sensors.sample(k, Eigen::Vector3d::Zero(), &raw[static_cast<std::size_t>(k * n)]);
  return raw;
}

double ns_per_epoch_filters_detection(int n, const std::vector<double>& raw, long epochs) {
  std::vector<ChannelFilter> filters(static_cast<std::size_t>(n), ChannelFilter(FilterSpec{}));
  GroupDetector det(group(n).h, 4e-5);
  std::vector<double> f(static_cast<std::size_t>(n));
  long alarms = 0;
  const double t0 = now_s();
  for (long k = 0; k < epochs; ++k) {
    bool ready = true;
    for (int i = 0; i < n; ++i) ready = filters[static_cast<std::size_t>(i)].push(raw[static_cast<std::size_t>(k * n + i)], f[static_cast<std::size_t>(i)]) && ready;
    if (ready && det.update(f.data())) ++alarms;
  }
  const double dt = now_s() - t0;
  g_sink = g_sink + static_cast<double>(alarms) + det.last_statistic();
  return dt / static_cast<double>(epochs) * 1e9;
}

double ns_per_epoch_detection(int n, const std::vector<double>& raw, long epochs) {
  GroupDetector det(group(n).h, 4e-5);
  double acc = 0.0;
  const double t0 = now_s();
  for (long k = 0; k < epochs; ++k) acc += det.statistic(&raw[static_cast<std::size_t>(k * n)]);
  const double dt = now_s() - t0;
  g_sink = g_sink + acc;
  return dt / static_cast<double>(epochs) * 1e9;
}

/// Baseline 1: a textbook detector, each sub-group estimate an Eigen dynamic product per epoch.
double ns_per_epoch_textbook_detection(int n, const std::vector<double>& raw, long epochs) {
  const MatrixX3 h = group(n).h;
  std::vector<Eigen::MatrixXd> est;
  for (int out = 0; out < n; ++out) {
    Eigen::MatrixXd sel = Eigen::MatrixXd::Zero(n - 1, n);
    MatrixX3 sub(n - 1, 3);
    for (int i = 0, r = 0; i < n; ++i)
      if (i != out) {
        sel(r, i) = 1.0;
        sub.row(r++) = h.row(i);
      }
    est.push_back(pseudo_inverse(sub) * sel);
  }
  double acc = 0.0;
  const double t0 = now_s();
  for (long k = 0; k < epochs; ++k) {
    const Eigen::Map<const Eigen::VectorXd> m(&raw[static_cast<std::size_t>(k * n)], n);
    std::vector<Eigen::VectorXd> w;
    for (const auto& e : est) w.push_back(e * m);
    double mx = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) mx = std::max(mx, (w[static_cast<std::size_t>(i)] - w[static_cast<std::size_t>(j)]).norm());
    acc += mx;
  }
  const double dt = now_s() - t0;
  g_sink = g_sink + acc;
  return dt / static_cast<double>(epochs) * 1e9;
}

/// Baseline 2: producing the raw samples themselves (sensor model + RNG).
double ns_per_epoch_sensor_model(int n, long epochs) {
  SensorArray sensors(group(n).h, group(n).sensors, 0.01, 7);
  std::vector<double> raw(static_cast<std::size_t>(n));
  double acc = 0.0;
  const double t0 = now_s();
  for (long k = 0; k < epochs; ++k) {
    sensors.sample(k, Eigen::Vector3d::Zero(), raw.data());
    acc += raw[0];
  }
  const double dt = now_s() - t0;
  g_sink = g_sink + acc;
  return dt / static_cast<double>(epochs) * 1e9;
}

double mc_channel_samples_per_s(int n, int threads, long runs, double duration_s) {
  DetectionTrial t;
  t.group = group(n);
  t.duration_s = duration_s;
  t.taus_deg_s = {4e-5, 3e-5, 2e-5};
  const double t0 = now_s();
  const auto out = mc::run_trials({t}, runs, 1, threads);
  const double dt = now_s() - t0;
  g_sink = g_sink + out[0][0].max_statistic;
  const double samples = static_cast<double>(runs) * duration_s * t.group.sample_rate_hz * n;
  return samples / dt;
}

/// Per-epoch cost of the whole pipeline of a group config (filters on every main and helper
/// channel, detection, and the strategy evaluating every epoch because a fault is detected
/// but too small to isolate). strategy=false: the same pipeline without isolation (baseline).
/// Default fault: a 2e-4 deg/s step in sensor 1 from the start (detected at tau = 4e-5, below
/// every thesis strategy's phi: their isolation runs every epoch and never commits).
/// fault_share: if given, the share of epochs spent with a fault detected.
double ns_per_epoch_pipeline(const GroupModel& g, bool strategy, long epochs, int channel = 0, double magnitude = 2e-4,
                             double onset_s = 0.0, double* fault_share = nullptr) {
  const int n = static_cast<int>(g.h.rows());
  const int nh = g.helper_count;
  SensorArray mains(g.h, g.sensors, g.dt_s(), 5);
  FaultSpec f;
  f.channel = channel;
  f.onset_s = onset_s;
  f.magnitude_deg_s = magnitude;
  if (magnitude > 0.0) mains.add_fault(f, 5);
  SensorArray helpers = make_helper_array(g, g.dt_s(), 6);
  std::vector<double> raw(static_cast<std::size_t>(n * epochs)), hraw(static_cast<std::size_t>(nh * epochs));
  for (long k = 0; k < epochs; ++k) {
    mains.sample(k, Eigen::Vector3d::Zero(), &raw[static_cast<std::size_t>(k * n)]);
    helpers.sample(k, Eigen::Vector3d::Zero(), hraw.data() + k * nh);
  }
  auto strat = strategy ? make_strategy_factory(g)() : nullptr;
  const bool owns = strat && strat->owns_detection();  // runs every epoch, healthy or not
  FdiPipeline pipe(g, std::move(strat));
  long isolations = 0, detected = 0;
  const double t0 = now_s();
  for (long k = 0; k < epochs; ++k) {
    const auto& o = pipe.step(k, &raw[static_cast<std::size_t>(k * n)], hraw.data() + k * nh);
    isolations += o.isolated_now >= 0;
    detected += o.detected;
  }
  const double dt = now_s() - t0;
  if (fault_share) *fault_share = static_cast<double>(detected) / static_cast<double>(epochs);
  if (strategy && !owns && (!pipe.output().detected || isolations > 0)) std::fprintf(stderr, "warning: isolation was not active all the time\n");
  g_sink = g_sink + static_cast<double>(isolations) + pipe.output().statistic_deg_s;
  return dt / static_cast<double>(epochs) * 1e9;
}

/// The real-data Monte Carlo's cost: every recording of the quadrotor dataset
/// replayed once through run_recording_trial on one core, as `fdi-montecarlo run` does per
/// run; returns the real-time factor (data seconds / wall seconds). strategy = false: the
/// pipeline alone (the baseline); fault: a 10 deg/s step in imu2 y at 10 s, replayed to the end.
double real_time_factor(const GroupModel& g, const std::vector<Recording>& recs, bool strategy, bool fault) {
  const StrategyFactory make = strategy ? make_strategy_factory(g) : StrategyFactory{};
  RecordingTrialOptions opt;
  opt.stop_at_first_isolation = false;
  double data_s = 0.0;
  const double t0 = now_s();
  for (const auto& r : recs) {
    std::optional<RecordingFault> f;
    if (fault) {
      RecordingFault rf;
      rf.spec.type = FaultType::step;
      rf.spec.magnitude_deg_s = 10.0;
      rf.spec.onset_s = 10.0;
      rf.unit = 1;
      rf.axis = 1;
      f = rf;
    }
    const RecordingOutcome o = run_recording_trial(g, r, strategy ? make() : nullptr, f, 1, opt);
    g_sink = g_sink + static_cast<double>(o.isolations);
    data_s += r.duration_s();
  }
  return data_s / (now_s() - t0);
}

}  // namespace

/// The measurements, after the command line.
static int bench(int reps, const std::string& real_dir);

int main(int argc, char** argv) {
  int reps = 7;
  std::string real_dir;
  CLI::App app("fdi-bench - per-epoch cost of the FDI core stages, Monte Carlo throughput, and the isolation\n"
               "strategies' added cost per epoch: medians over REPS repetitions (see BENCHMARKS.md)\n",
               "fdi-bench");
  fdi::cli::conventions(app);
  app.add_option("REPS", reps, "repetitions per measurement (default 7)")->transform(cli::whole_number(1, 1000));
  app.add_option("--real-data", real_dir,
                 "only the real-data Monte Carlo's cost: replay every path_* of DIR (the quadrotor dataset's "
                 "horizontal/ folder, data/quadrotor-mimu/horizontal in the source tree)")
      ->type_name("DIR");
  if (int rc = fdi::cli::parse(app, argc, argv); rc >= 0) return rc;
  return fdi::run_main<config::ConfigError, recording::RecordingError, PluginError, ModelError>(
      "fdi-bench", [&] { return bench(reps, real_dir); });
}

static int bench(int reps, const std::string& real_dir) {
  if (!real_dir.empty()) {
    // the target: the real-data Monte Carlo >= 1000x faster than real time per core
    const GroupModel g = config::load_group(paths::find_config("groups/quadrotor_mimu.yaml"));
    const config::Document doc = config::Document::parse("recordings: [\"" + real_dir + "/path_*\"]\n", "--real-data", ".");
    const config::Node list = doc.top("recordings");
    std::vector<Recording> recs;
    for (const auto& ref : recording::recordings_from(
             list, recording::load_recording_format(paths::find_config("recordings/quadrotor_mimu_paths.yaml"))))
      recs.push_back(recording::load_recording(ref.format, ref.path));
    double total_s = 0.0;
    for (const auto& r : recs) total_s += r.duration_s();
    std::printf("fdi-bench --real-data: %zu recordings, %.0f s of data, one core, medians over %d repetitions\n\n",
                recs.size(), total_s, reps);
    std::vector<double> base, healthy, faulty;
    for (int r = 0; r < reps; ++r) {
      base.push_back(real_time_factor(g, recs, false, false));
      healthy.push_back(real_time_factor(g, recs, true, false));
      faulty.push_back(real_time_factor(g, recs, true, true));
    }
    std::printf("%-60s %10s\n", "replay (one core)", "x real time");
    std::printf("%-60s %10.0f\n", "baseline: trial + pipeline, no strategy", median(base));
    std::printf("%-60s %10.0f\n", "imu_array, as recorded", median(healthy));
    std::printf("%-60s %10.0f\n", "imu_array, 10 deg/s step at 10 s, replayed to the end", median(faulty));
    std::printf("ratio baseline / imu_array as recorded: %.1f\n", median(base) / median(healthy));
    return 0;
  }
  const long epochs = 2'000'000;
  std::printf("fdi-bench: medians over %d repetitions\n\n", reps);
  std::printf("%-44s %12s %12s\n", "per-epoch cost (one core)", "4 channels", "5 channels");
  struct Row {
    const char* name;
    double v4, v5;
  };
  std::vector<Row> rows;
  auto measure = [&](const char* name, auto fn) {
    std::vector<double> a, b;
    for (int r = 0; r < reps; ++r) {
      a.push_back(fn(4));
      b.push_back(fn(5));
    }
    rows.push_back({name, median(a), median(b)});
    std::printf("%-44s %9.1f ns %9.1f ns\n", name, rows.back().v4, rows.back().v5);
  };
  const auto raw4 = make_samples(4, epochs);
  const auto raw5 = make_samples(5, epochs);
  auto raw = [&](int n) -> const std::vector<double>& { return n == 4 ? raw4 : raw5; };
  measure("filters + detection (fdi core)", [&](int n) { return ns_per_epoch_filters_detection(n, raw(n), epochs); });
  measure("detection only (fdi core)", [&](int n) { return ns_per_epoch_detection(n, raw(n), epochs); });
  measure("baseline: textbook Eigen detection only", [&](int n) { return ns_per_epoch_textbook_detection(n, raw(n), epochs); });
  measure("baseline: sensor model (sample generation)", [&](int n) { return ns_per_epoch_sensor_model(n, epochs); });
  std::printf("ratio textbook detection / core detection: %.1f (4 ch), %.1f (5 ch)\n\n", rows[2].v4 / rows[1].v4,
              rows[2].v5 / rows[1].v5);

  std::printf("%-44s %14s %14s\n", "Monte Carlo throughput (channel-samples/s)", "4 channels", "5 channels");
  for (int threads : {1, 2}) {
    std::vector<double> a, b;
    for (int r = 0; r < std::max(1, reps / 2); ++r) {
      a.push_back(mc_channel_samples_per_s(4, threads, 40, 100.0));
      b.push_back(mc_channel_samples_per_s(5, threads, 40, 100.0));
    }
    std::printf("%d thread%-36s %14.3e %14.3e\n", threads, threads == 1 ? "" : "s", median(a), median(b));
  }

  std::printf("\n%-44s %14s %14s %8s\n", "per-epoch cost with isolation active", "pipeline", "no strategy", "added");
  for (const char* name : {"aux_sensor", "five_principal", "knn_cluster"}) {
    const GroupModel g = config::load_group(paths::find_config(std::string("groups/") + name + ".yaml"));
    std::vector<double> with, without;
    for (int r = 0; r < reps; ++r) {
      with.push_back(ns_per_epoch_pipeline(g, true, 300000));
      without.push_back(ns_per_epoch_pipeline(g, false, 300000));
    }
    std::printf("%-44s %11.1f ns %11.1f ns %5.1f ns\n", (std::string(name) + " (" + std::to_string(g.h.rows()) + " mains, " +
                                                       std::to_string(g.helper_count) + " helpers)").c_str(),
                median(with), median(without), median(with) - median(without));
  }
  // parity_glr runs on every epoch (it owns detection): healthy, and in a fault state that
  // lasts (a step in sensor 2 from 10 s, after the calibration, detected but too small to
  // commit: the GLR and the fault estimate run every epoch; 'fault' = share of epochs detected)
  std::printf("%-44s %14s %14s %8s %6s\n", "", "", "", "", "fault");
  for (const char* name : {"parity_glr", "parity_glr_cluster"}) {
    const GroupModel g = config::load_group(paths::find_config(std::string("groups/") + name + ".yaml"));
    const double small = g.helper_count > 1 ? 2e-3 : 3e-5;
    for (const double mag : {0.0, small}) {
      std::vector<double> with, without;
      double share = 0.0;
      for (int r = 0; r < reps; ++r) {
        with.push_back(ns_per_epoch_pipeline(g, true, 100000, 1, mag, 10.0, &share));
        without.push_back(ns_per_epoch_pipeline(g, false, 100000, 1, mag, 10.0));
      }
      std::printf("%-44s %11.1f ns %11.1f ns %5.1f ns %5.0f%%\n",
                  (std::string(name) + (mag > 0 ? ", in a fault" : ", healthy") + " (" + std::to_string(g.helper_count) + " helpers)").c_str(),
                  median(with), median(without), median(with) - median(without), 100.0 * share);
    }
  }
  return 0;
}
