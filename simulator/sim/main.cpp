// fdi-sim: publishes the channels of one or more sensor groups as fdi/sample, one sample per
// channel per epoch, from a scenario (sensor set, trajectory, fault schedule) or from a
// recorded 3-axis IMU log converted to the group's geometry (sec. 4.8).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>

#include "convert.hpp"
#include "dds_cli.hpp"
#include "fdi/paths.hpp"
#include "domain.hpp"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/simulation/rng.hpp"
#include "fdi/simulation/sensor_model.hpp"
#include "scenario_config.hpp"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;
using fdi::config::BadSampleSpec;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct Options {
  std::string scenario;
  int domain = 0;
  bool fast = false;        // as fast as possible (overrides the scenario's real_time)
  double rate_hz = 0.0;     // overrides the scenario's rate
  double duration_s = 0.0;  // overrides the scenario's duration
  int wait_readers = 0;     // wait until this many sample readers matched (max 10 s)
  long deadline_ms = 100;   // offered deadline (<= the service's requested one)
  long lease_ms = 1000;     // offered liveliness lease (<= the service's)
  bool quiet = false;
};

/// A 3-axis log: one row per epoch, the x, y, z columns scaled to the group's unit.
std::vector<Eigen::Vector3d> read_log(const fdi::config::ReplaySpec& r) {
  std::ifstream in(r.file);
  if (!in) throw std::runtime_error("cannot open replay log " + r.file);
  std::vector<Eigen::Vector3d> rows;
  std::string line;
  long ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    Eigen::Vector3d v;
    bool ok = true;
    for (int a = 0; a < 3 && ok; ++a) {
      const auto col = static_cast<std::size_t>(r.columns[static_cast<std::size_t>(a)]);
      if (col >= cells.size()) {
        ok = false;
        break;
      }
      char* end = nullptr;
      v(a) = std::strtod(cells[col].c_str(), &end);
      ok = end != cells[col].c_str() && std::isfinite(v(a));
    }
    if (!ok) {
      if (rows.empty()) continue;  // a header line
      throw std::runtime_error(r.file + ":" + std::to_string(ln) + ": expected numbers in columns " +
                               std::to_string(r.columns[0]) + ", " + std::to_string(r.columns[1]) + ", " +
                               std::to_string(r.columns[2]));
    }
    rows.push_back(v * r.scale);
  }
  if (rows.empty()) throw std::runtime_error(r.file + ": no data rows");
  return rows;
}

/// Produces the channels of one group, epoch by epoch (mains, then helpers).
class GroupSource {
 public:
  GroupSource(const fdi::config::ScenarioGroup& g, double dt_s, std::uint64_t seed)
      : cfg_(g),
        n_main_(static_cast<int>(g.group.h.rows())),
        n_helper_(g.group.helper_count),
        mains_(g.group.h, g.group.sensors, dt_s, fdi::derive_seed(seed, 1)),
        helpers_(fdi::make_helper_array(g.group, dt_s, fdi::derive_seed(seed, 2))),
        values_(static_cast<std::size_t>(n_main_ + n_helper_)) {
    if (g.replay) {
      log_ = read_log(*g.replay);
      for (int c = 0; c < n_main_ + n_helper_; ++c) noise_.emplace_back(fdi::derive_seed(seed, 3, static_cast<std::uint64_t>(c)));
      for (std::size_t i = 0; i < g.faults.size(); ++i)
        injectors_.emplace_back(g.faults[i], dt_s, fdi::derive_seed(seed, 4, i));
    } else {
      for (std::size_t i = 0; i < g.faults.size(); ++i) {
        if (g.faults[i].channel < n_main_) mains_.add_fault(g.faults[i], fdi::derive_seed(seed, 4, i));
        else {  // a fault in a helper channel
          fdi::FaultSpec f = g.faults[i];
          f.channel -= n_main_;
          helpers_.add_fault(f, fdi::derive_seed(seed, 4, i));
        }
      }
    }
  }
  int channels() const { return n_main_ + n_helper_; }
  long log_rows() const { return static_cast<long>(log_.size()); }
  bool replay() const { return !log_.empty(); }

  const std::vector<double>& at(long k, double t_s) {
    if (log_.empty()) {
      const Eigen::Vector3d w = cfg_.trajectory.at(t_s);
      mains_.sample(k, w, values_.data());
      helpers_.sample(k, w, values_.data() + n_main_);
      return values_;
    }
    // sec. 4.8: m4 = H m3; white noise of 1/3 the log's variance raises it by 2/sqrt(3)
    const Eigen::Vector3d& m3 = log_[static_cast<std::size_t>(k) % log_.size()];
    const double add_sigma = cfg_.replay->log_noise_sigma / std::sqrt(3.0);
    for (int c = 0; c < n_main_; ++c)
      values_[static_cast<std::size_t>(c)] = cfg_.group.h.row(c).dot(m3) + add_sigma * noise_[static_cast<std::size_t>(c)].normal();
    for (int c = 0; c < n_helper_; ++c)
      values_[static_cast<std::size_t>(n_main_ + c)] = cfg_.group.helper_axis.dot(m3) +
          cfg_.group.helper_spec.noise_sigma_deg_s * noise_[static_cast<std::size_t>(n_main_ + c)].normal();
    for (auto& inj : injectors_) {
      auto& v = values_[static_cast<std::size_t>(inj.spec().channel)];
      v = inj.apply(k, v);
    }
    return values_;
  }
  double range(int c) const {
    return c < n_main_ ? cfg_.group.sensors[static_cast<std::size_t>(c)].range_deg_s : cfg_.group.helper_spec.range_deg_s;
  }

 private:
  const fdi::config::ScenarioGroup& cfg_;
  int n_main_, n_helper_;
  fdi::SensorArray mains_, helpers_;
  std::vector<double> values_;
  std::vector<Eigen::Vector3d> log_;
  std::vector<fdi::Rng> noise_;
  std::vector<fdi::FaultInjector> injectors_;
};

class SimApp : public DataWriterListener {
 public:
  SimApp(fdi::config::ScenarioConfig sc, Options opt)
      : sc_(std::move(sc)), opt_(std::move(opt)), domain_(opt_.domain, "fdi-sim") {
    fd::SampleQos q;
    q.deadline_ms = opt_.deadline_ms;
    q.liveliness_lease_ms = opt_.lease_ms;
    q.depth = 256;
    q.keep_all = opt_.fast || !sc_.real_time;  // as fast as possible, but never faster than the readers
    writer_ = domain_.make_sample_writer(q, this, StatusMask::publication_matched());
    spdlog::info("fdi-sim on domain {} (participant id {} requested)", opt_.domain, domain_.requested_participant_id());
  }
  ~SimApp() override {
    if (writer_) writer_->set_listener(nullptr);
  }
  SimApp(const SimApp&) = delete;
  SimApp& operator=(const SimApp&) = delete;

  void on_publication_matched(DataWriter*, const PublicationMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (!opt_.quiet) spdlog::info("sample readers matched: {}", s.current_count);
  }

  int run() {
    const double rate = opt_.rate_hz > 0 ? opt_.rate_hz : sc_.effective_rate_hz();
    const double dt = 1.0 / rate;
    const bool real_time = sc_.real_time && !opt_.fast;
    double duration = opt_.duration_s > 0 ? opt_.duration_s : sc_.duration_s;
    std::vector<GroupSource> sources;
    sources.reserve(sc_.groups.size());
    for (std::size_t i = 0; i < sc_.groups.size(); ++i) sources.emplace_back(sc_.groups[i], dt, fdi::derive_seed(sc_.seed, i, 0x51));
    for (const auto& s : sources)
      if (s.replay()) duration = std::min(duration, static_cast<double>(s.log_rows()) * dt);
    const auto epochs = static_cast<long>(std::llround(duration * rate));
    // discovery: wait for readers (or the scenario's start delay)
    const auto t_wait = std::chrono::steady_clock::now();
    while (!g_stop.load()) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wait).count();
      if (opt_.wait_readers > 0 ? (matched_.load() >= opt_.wait_readers && waited >= 0.2) || waited > 10.0 : waited >= sc_.start_delay_s) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (opt_.wait_readers > 0 && matched_.load() < opt_.wait_readers)
      spdlog::warn("only {} of {} sample readers matched after 10 s; publishing anyway", matched_.load(), opt_.wait_readers);
    if (!opt_.quiet)
      spdlog::info("scenario '{}': {} group(s), {} epochs at {} Hz ({}), {} s", sc_.name, sources.size(), epochs, rate,
                   real_time ? "real time" : "as fast as possible", duration);
    fdi::msg::Sample m;
    const auto t0 = std::chrono::steady_clock::now();
    long last_report = -1;
    long k = 0;
    for (; k < epochs && !g_stop.load(); ++k) {
      if (real_time) std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(k) * dt * 1e9)));
      const double t_s = static_cast<double>(k) * dt;
      for (std::size_t gi = 0; gi < sources.size(); ++gi) {
        const auto& g = sc_.groups[gi];
        std::vector<double> v = sources[gi].at(k, t_s);
        const auto q = fd::to_msg(g.quantity);
        for (const BadSampleSpec& b : g.bad_samples) {  // value replacements
          if (b.epoch != k) continue;
          auto& x = v[static_cast<std::size_t>(b.channel)];
          if (b.kind == BadSampleSpec::Kind::nan) x = std::numeric_limits<double>::quiet_NaN();
          if (b.kind == BadSampleSpec::Kind::pos_inf) x = std::numeric_limits<double>::infinity();
          if (b.kind == BadSampleSpec::Kind::neg_inf) x = -std::numeric_limits<double>::infinity();
          if (b.kind == BadSampleSpec::Kind::beyond_range) x = 2.0 * sources[gi].range(b.channel);
        }
        for (int c = 0; c < sources[gi].channels(); ++c) write(m, g.id, c, static_cast<std::uint64_t>(k), q, v[static_cast<std::size_t>(c)]);
        for (const BadSampleSpec& b : g.bad_samples) {  // extra samples
          if (b.epoch != k) continue;
          const double x = v[static_cast<std::size_t>(b.channel)];
          switch (b.kind) {
            case BadSampleSpec::Kind::duplicate_epoch: write(m, g.id, b.channel, static_cast<std::uint64_t>(k), q, x + 1000.0); break;
            case BadSampleSpec::Kind::old_epoch: write(m, g.id, b.channel, static_cast<std::uint64_t>(k - 50), q, x + 1000.0); break;
            case BadSampleSpec::Kind::unknown_channel: write(m, g.id, sources[gi].channels() + 5, static_cast<std::uint64_t>(k), q, x); break;
            case BadSampleSpec::Kind::wrong_group: write(m, "not_a_configured_group", b.channel, static_cast<std::uint64_t>(k), q, x); break;
            default: break;
          }
        }
      }
      const long second = static_cast<long>(t_s);
      if (!opt_.quiet && real_time && second != last_report) {
        last_report = second;
        spdlog::info("t = {:>5.1f} s  epoch {:>7} / {}", t_s, k, epochs);
      }
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!opt_.quiet)
      spdlog::info("published {} epochs x {} channel(s) in {:.2f} s ({:.0f} epochs/s){}", k, total_channels(sources), elapsed,
                   static_cast<double>(k) / std::max(elapsed, 1e-9), g_stop.load() ? " (interrupted)" : "");
    if (write_failures_ > 0) spdlog::warn("{} sample(s) could not be written (a reader stopped acknowledging)", write_failures_);
    // let reliable traffic drain before the participant goes
    writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2.0));
    return 0;
  }

 private:
  static int total_channels(const std::vector<GroupSource>& s) {
    int n = 0;
    for (const auto& g : s) n += g.channels();
    return n;
  }
  void write(fdi::msg::Sample& m, const std::string& group, int channel, std::uint64_t epoch, fdi::msg::Quantity q, double value) {
    m.group_id(group);
    m.channel_id(static_cast<std::uint16_t>(channel));
    m.epoch(epoch);
    m.quantity(q);
    m.value(value);
    m.timestamp_ns(fd::wall_ns());
    if (!writer_->write(&m)) ++write_failures_;  // KEEP_ALL: a reader that stopped acking for 2 s
  }

  fdi::config::ScenarioConfig sc_;
  Options opt_;
  fd::Domain domain_;
  DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
  std::uint64_t write_failures_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli(
      "Publishes one fdi/sample per channel per epoch for every group of a scenario: simulated\n"
      "sensors on a trajectory with a fault schedule, or a replayed 3-axis IMU log (sec. 4.8).",
      "fdi-sim");
  fdi::cli::conventions(cli);
  Options opt;
  cli.add_option("--scenario", opt.scenario, "scenario YAML (default: configs/scenarios/step_fault_demo.yaml)")->type_name("FILE");
  fd::add_domain_option(cli, opt.domain, "DDS domain id 0..232 (default 0)");
  cli.add_flag("--fast", opt.fast, "publish as fast as possible instead of in real time");
  cli.add_option("--rate", opt.rate_hz, "epoch rate (default: the groups' sample rate)")->type_name("HZ")->check(fd::positive_number());
  cli.add_option("--duration", opt.duration_s, "stop after S seconds of scenario time (default: the scenario's)")
      ->type_name("S")
      ->check(fd::positive_number());
  cli.add_option("--wait-readers", opt.wait_readers, "start once N sample readers matched (at most 10 s) instead of start_delay_s")
      ->type_name("N")
      ->transform(fd::whole_number(1, 1000, "a whole number of readers >= 1"));
  cli.add_option("--deadline-ms", opt.deadline_ms, "offered DDS deadline (default 100; must be <= the service's deadline_ms)")
      ->type_name("MS")
      ->transform(fd::whole_number(1, 3600000, "a whole number of ms >= 1"));
  cli.add_flag("--quiet", opt.quiet, "no progress lines");
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  spdlog::set_default_logger(spdlog::stderr_color_mt("fdi-sim"));  // logs on stderr, like any daemon
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [fdi-sim] [%^%l%$] %v");
  fdi::config::ScenarioConfig sc;
  try {
    if (opt.scenario.empty()) opt.scenario = fdi::paths::find_config("scenarios/step_fault_demo.yaml");
    sc = fdi::config::load_scenario(opt.scenario);
    fd::load_profiles();
  } catch (const fdi::config::ConfigError& e) {
    std::cerr << "fdi-sim: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-sim: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    SimApp app(std::move(sc), opt);
    return app.run();
  } catch (const std::exception& e) {
    std::cerr << "fdi-sim: " << e.what() << "\n";
    return 1;
  }
}
