#include "sim_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>

#include "fdi/dds/convert.hpp"
#include "fdi/mcap/mcap_reader.hpp"
#include "fdiPubSubTypes.h"
#include "fdi/recording/recording_io.hpp"
#include "fdi/simulation/retimed_recording.hpp"
#include "fdi/model/units.hpp"
#include "ros2_msgs.h"
#include "fdi/simulation/faults.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/simulation/rng.hpp"
#include "fdi/simulation/sensor_model.hpp"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;
using fdi::config::BadSampleSpec;

namespace fdi::sim {

namespace {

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

}  // namespace

/// Produces the channels of one group, epoch by epoch (mains, then helpers).
class GroupSource {
 public:
  /// recording: the group's loaded recording, if it replays one (it must outlive the source).
  GroupSource(const fdi::config::ScenarioGroup& g, double dt_s, std::uint64_t seed, const fdi::Recording* recording)
      : cfg_(g),
        n_main_(static_cast<int>(g.group.h.rows())),
        n_helper_(g.group.helper_count),
        mains_(g.group.h, g.group.sensors, dt_s, fdi::derive_seed(seed, 1)),
        helpers_(fdi::make_helper_array(g.group, dt_s, fdi::derive_seed(seed, 2))),
        values_(static_cast<std::size_t>(n_main_ + n_helper_)),
        present_(static_cast<std::size_t>(n_main_ + n_helper_), 1),
        recording_(recording) {
    if (g.replay || recording_) {
      if (g.replay) log_ = read_log(*g.replay);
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
  const fdi::Recording* recording() const { return recording_; }
  /// Whether channel c has a sample at the epoch at() last produced (a recording's unit can
  /// drop one: it is then not published).
  bool present(int c) const { return present_[static_cast<std::size_t>(c)] != 0; }

  const std::vector<double>& at(long k, double t_s) {
    if (recording_) return from_recording(k);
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
  /// The recording's epoch k: unit u's x, y, z are the group's unit u's channels.
  const std::vector<double>& from_recording(long k) {
    const auto& units = cfg_.group.units;
    for (std::size_t u = 0; u < units.size(); ++u) {
      const double* v = recording_->at(k, static_cast<int>(u));
      const bool has = recording_->has(k, static_cast<int>(u));
      for (int a = 0; a < 3; ++a) {
        const auto c = static_cast<std::size_t>(units[u].first_channel + a);
        values_[c] = v[a];
        present_[c] = has ? 1 : 0;
      }
    }
    for (auto& inj : injectors_) {
      const auto c = static_cast<std::size_t>(inj.spec().channel);
      if (present_[c]) values_[c] = inj.apply(k, values_[c]);  // a dropped sample carries no fault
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
  std::vector<std::uint8_t> present_;
  const fdi::Recording* recording_ = nullptr;
  std::vector<Eigen::Vector3d> log_;
  std::vector<fdi::Rng> noise_;
  std::vector<fdi::FaultInjector> injectors_;
};

SimApp::SimApp(fdi::config::ScenarioConfig sc, Options opt, std::vector<std::optional<fdi::Recording>> recordings)
    : sc_(std::move(sc)), opt_(std::move(opt)), recordings_(std::move(recordings)) {
  qos_.deadline_ms = opt_.deadline_ms;
  qos_.liveliness_lease_ms = opt_.lease_ms;
  qos_.depth = opt_.history_depth;
  qos_.keep_all = opt_.fast || !sc_.real_time;  // as fast as possible, but never faster than the readers
  // each topic's writer only if something goes out on it (the readers to wait for, below)
  for (const auto& g : sc_.groups) {
    const bool unit = g.wire == fdi::config::WireMode::unit;
    uses_unit_ = uses_unit_ || unit;
    uses_channel_ = uses_channel_ || !unit || g.group.single_axis_count() > 0 || g.group.helper_count > 0;
    for (const BadSampleSpec& b : g.bad_samples) uses_channel_ = uses_channel_ || b.kind != BadSampleSpec::Kind::unknown_unit;
  }
  if (!opt_.ros2_imu_pattern.empty()) uses_channel_ = uses_unit_ = false;  // the units go out as ROS 2 IMUs only
  if (!opt_.replay_path.empty()) uses_channel_ = uses_unit_ = true;         // whatever the recording holds
  join();
  spdlog::info("fdi-sim on domain {} (participant id {} requested)", opt_.domain, domain_->requested_participant_id());
}

SimApp::~SimApp() { leave(); }

namespace {
/// PATTERN with {unit} the 1-based unit number and {name} the unit's name.
std::string ros2_topic_for(const std::string& pattern, std::size_t unit, const std::string& name) {
  std::string t = pattern;
  for (auto [key, value] : {std::pair<std::string, std::string>{"{unit}", std::to_string(unit + 1)}, {"{name}", name}})
    for (std::size_t at = t.find(key); at != std::string::npos; at = t.find(key, at + value.size())) t.replace(at, key.size(), value);
  return t;
}
}  // namespace

void SimApp::join() {
  // The services' lease (1 s; 5 s secured), not Fast DDS's 20 s: a participant cut off from the
  // others (a link down for seconds) is then dropped by them and drops them in turn, and both
  // sides discover each other afresh once the link is back. With leases this far apart, only
  // the side with the short lease is dropped: Fast DDS 2.9.1 then often never matches the pair
  // again (docs/wire-contract.md, "Leases"). A stall of this process longer than the lease:
  // rejoin().
  domain_ = std::make_unique<fd::Domain>(opt_.domain, "fdi-sim", opt_.security, fd::service_participant_lease_ms(opt_.security.enabled()));
  matched_.store(0);
  unit_matched_.store(0);
  if (uses_channel_) writer_ = domain_->make_sample_writer(qos_, this, StatusMask::publication_matched());
  if (uses_unit_) unit_writer_ = domain_->make_unit_sample_writer(qos_, this, StatusMask::publication_matched());
  if (!opt_.ros2_imu_pattern.empty()) {
    ros2_writers_.clear();
    ros2_topics_.clear();
    ros2_writer_of_.clear();
    for (const auto& g : sc_.groups)
      for (std::size_t u = 0; u < g.group.units.size(); ++u) {
        const std::string t = ros2_topic_for(opt_.ros2_imu_pattern, u, g.group.units[u].name);
        const std::string dds_topic = fd::ros2_dds_topic(t);
        const auto at = std::find(ros2_topics_.begin(), ros2_topics_.end(), dds_topic);
        ros2_writer_of_.push_back(static_cast<std::size_t>(at - ros2_topics_.begin()));
        if (at != ros2_topics_.end()) continue;  // a driver publishes its gyro and accelerometer in one message
        ros2_writers_.push_back(domain_->make_ros2_imu_writer_on(t, opt_.ros2_reliable));
        ros2_topics_.push_back(dds_topic);
      }
  }
}

void SimApp::leave() {
  fdi::dds::Domain::retire({}, {writer_, unit_writer_});  // their matched callbacks count into this
  writer_ = unit_writer_ = nullptr;
  ros2_writers_.clear();  // (no listener: deleted with the participant)
  domain_.reset();
}

void SimApp::rejoin(std::int64_t stalled_ns) {
  spdlog::warn("{}", fd::rejoin_text(stalled_ns, domain_->announced_lease_ms()));
  leave();
  join();
  spdlog::info("joined domain {} again (participant id {} requested)", opt_.domain, domain_->requested_participant_id());
}

void SimApp::on_publication_matched(DataWriter* w, const PublicationMatchedStatus& s) {
  // by topic: this can run inside make_*_writer, before the pointer is stored
  const bool unit = w->get_topic()->get_name() == fd::kUnitSampleTopic;
  (unit ? unit_matched_ : matched_).store(s.current_count);
  if (!opt_.quiet) spdlog::info("readers of {} matched: {}", unit ? fd::kUnitSampleTopic : fd::kSampleTopic, s.current_count);
}

bool SimApp::wait_for_sample_readers(double start_delay_s) {
  const auto t_wait = std::chrono::steady_clock::now();
  auto readers_matched = [&] {
    return (!writer_ || matched_.load() >= opt_.wait_readers) && (!unit_writer_ || unit_matched_.load() >= opt_.wait_readers);
  };
  while (!stop_.load()) {
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wait).count();
    if (opt_.wait_readers > 0 ? (readers_matched() && waited >= 0.2) || waited > wait_limit_s() : waited >= start_delay_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (opt_.wait_readers > 0 && !readers_matched() && !stop_.load()) {
    std::cerr << fmt::format("fdi-sim: only {} of {} sample readers{} matched within {:.0f} s on domain {}; nothing published",
                             writer_ ? matched_.load() : unit_matched_.load(), opt_.wait_readers,
                             writer_ && unit_writer_ ? fmt::format(" ({} unit sample readers)", unit_matched_.load()) : "",
                             wait_limit_s(), opt_.domain)
              << std::endl;
    return false;
  }
  return true;
}

int SimApp::run() {
  if (!opt_.ros2_imu_pattern.empty()) return run_ros2();
  if (!opt_.replay_path.empty()) return run_replay();
  const double rate = opt_.rate_hz > 0 ? opt_.rate_hz : sc_.effective_rate_hz();
  const double dt = 1.0 / rate;
  const bool real_time = sc_.real_time && !opt_.fast;
  double duration = opt_.duration_s > 0 ? opt_.duration_s : sc_.duration_s;
  std::vector<GroupSource> sources;
  sources.reserve(sc_.groups.size());
  for (std::size_t i = 0; i < sc_.groups.size(); ++i)
    sources.emplace_back(sc_.groups[i], dt, fdi::derive_seed(sc_.seed, i, 0x51), recordings_[i] ? &*recordings_[i] : nullptr);
  for (const auto& s : sources)
    if (s.replay()) duration = std::min(duration, static_cast<double>(s.log_rows()) * dt);
  auto epochs = static_cast<long>(std::llround(duration * rate));
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const fdi::Recording* r = sources[i].recording();
    if (!r) continue;
    epochs = std::min(epochs, r->epochs);
    for (const auto& f : sc_.groups[i].faults)
      if (fdi::onset_index(f.onset_s, 1.0 / r->sample_rate_hz) >= r->epochs)
        spdlog::warn("group {}: the fault on channel {} starts at {} s, after the recording's {:.1f} s: it never shows",
                     sc_.groups[i].id, f.channel + 1, f.onset_s, r->duration_s());
  }
  if (!wait_for_sample_readers(sc_.start_delay_s)) return 1;
  if (!opt_.quiet)
    spdlog::info("scenario '{}': {} group(s), {} epochs at {} Hz ({}), {} s", sc_.name, sources.size(), epochs, rate,
                 real_time ? "real time" : "as fast as possible", static_cast<double>(epochs) * dt);
  fdi::msg::Sample m;
  fdi::msg::UnitSample um;
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t t0_wall_ns = fd::wall_ns();
  long last_report = -1;
  long k = 0;
  for (; k < epochs && !stop_.load(); ++k) {
    if (real_time) std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(k) * dt * 1e9)));
    if (const std::int64_t stalled_ns = stall_clock_.take_stall_past(domain_->announced_lease_ms())) rejoin(stalled_ns);
    const double t_s = static_cast<double>(k) * dt;
    for (std::size_t gi = 0; gi < sources.size(); ++gi) {
      const auto& g = sc_.groups[gi];
      GroupSource& src = sources[gi];
      std::vector<double> v = src.at(k, t_s);
      const auto q = fd::to_msg(g.quantity);
      // a recording's samples carry the times of its grid; simulated ones the wall clock
      const fdi::Recording* rec = src.recording();
      const std::int64_t ts = rec ? t0_wall_ns + std::llround(static_cast<double>(k) * 1e9 / rec->sample_rate_hz) : fd::wall_ns();
      for (const BadSampleSpec& b : g.bad_samples) {  // value replacements
        if (b.epoch != k || b.kind == BadSampleSpec::Kind::unknown_unit) continue;
        auto& x = v[static_cast<std::size_t>(b.channel)];
        if (b.kind == BadSampleSpec::Kind::nan) x = std::numeric_limits<double>::quiet_NaN();
        if (b.kind == BadSampleSpec::Kind::pos_inf) x = std::numeric_limits<double>::infinity();
        if (b.kind == BadSampleSpec::Kind::neg_inf) x = -std::numeric_limits<double>::infinity();
        if (b.kind == BadSampleSpec::Kind::beyond_range) x = 2.0 * src.range(b.channel);
      }
      const bool by_unit = g.wire == fdi::config::WireMode::unit;
      const auto& units = g.group.units;
      const auto epoch = static_cast<std::uint64_t>(k);
      for (int c = 0; c < src.channels(); ++c) {
        const bool in_unit = static_cast<std::size_t>(c) < g.group.channel_unit.size() && g.group.channel_unit[static_cast<std::size_t>(c)] >= 0;
        if ((by_unit && in_unit) || !src.present(c)) continue;
        write(m, g.id, c, epoch, q, v[static_cast<std::size_t>(c)], ts);
      }
      if (by_unit)
        for (std::size_t u = 0; u < units.size(); ++u)
          if (src.present(units[u].first_channel))
            write_unit(um, g.id, static_cast<int>(u), epoch, q, &v[static_cast<std::size_t>(units[u].first_channel)], ts);
      for (const BadSampleSpec& b : g.bad_samples) {  // extra samples (per channel, but an unknown unit's)
        if (b.epoch != k) continue;
        if (b.kind == BadSampleSpec::Kind::unknown_unit) {
          write_unit(um, g.id, static_cast<int>(units.size()) + 5, epoch, q, &v[static_cast<std::size_t>(units[0].first_channel)], ts);
          continue;
        }
        const double x = v[static_cast<std::size_t>(b.channel)];
        switch (b.kind) {
          case BadSampleSpec::Kind::duplicate_epoch: write(m, g.id, b.channel, epoch, q, x + 1000.0, ts); break;
          case BadSampleSpec::Kind::old_epoch: write(m, g.id, b.channel, static_cast<std::uint64_t>(k - 50), q, x + 1000.0, ts); break;
          case BadSampleSpec::Kind::unknown_channel: write(m, g.id, src.channels() + 5, epoch, q, x, ts); break;
          case BadSampleSpec::Kind::wrong_group: write(m, "not_a_configured_group", b.channel, epoch, q, x, ts); break;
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
                 static_cast<double>(k) / std::max(elapsed, 1e-9), stop_.load() ? " (interrupted)" : "");
  if (write_failures_ > 0) spdlog::warn("{} sample(s) could not be written (a reader stopped acknowledging)", write_failures_);
  // let reliable traffic drain before the participant goes
  for (DataWriter* w : {writer_, unit_writer_})
    if (w) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2.0));
  return 0;
}

/// --ros2-imu: the recordings' units as ROS 2 IMU drivers publish them. Each group's recording,
/// with the scenario's faults applied on its grid (GroupSource), is what the units measure; each
/// unit then samples it on its own clock (--unit-clocks: rate, phase, drift, stamp jitter, FIFO
/// bursts, drops, late and bad samples drawn from the scenario's seed, fdi::unit_samples; else
/// the grid's rate and instants), and every sample is written when it arrives, stamped with its
/// own time.
int SimApp::run_ros2() {
  struct Msg {
    std::int64_t arrival_ns;
    std::size_t writer;
    std::int64_t stamp_ns;
    std::array<double, 3> w, a;  // deg/s, m/s^2
    bool has_w, has_a;           // what the message gives (the other field's covariance [0] = -1)
  };
  // what each unit measures: the recording with the scenario's faults, on the grid
  std::vector<Msg> msgs;
  std::vector<std::string> frames(ros2_writers_.size());
  const std::int64_t t0_wall_ns = fd::wall_ns() + 1'000'000'000;  // after the readers' wait, below (shifted if it is longer)
  // per topic: the clock and draws of the first unit on it (a paired unit on the same topic
  // samples at the same instants: its samples join the same messages), and where its samples are
  struct TopicClock {
    bool drawn = false;
    fdi::UnitClock clock;
    std::uint64_t seed = 0;
  };
  std::vector<TopicClock> topic_clock(ros2_writers_.size());
  std::map<std::pair<std::size_t, std::int64_t>, std::size_t> msg_at;  // (writer, stamp) -> index in msgs
  std::size_t flat = 0;
  long epochs_total = 0;
  for (std::size_t gi = 0; gi < sc_.groups.size(); ++gi) {
    const auto& g = sc_.groups[gi];
    const fdi::Recording* rec = recordings_[gi] ? &*recordings_[gi] : nullptr;
    if (!rec) throw std::invalid_argument("--ros2-imu publishes recordings of 3-axis units: group " + g.id + " replays none");
    const double dt = 1.0 / rec->sample_rate_hz;
    GroupSource src(g, dt, fdi::derive_seed(sc_.seed, gi, 0x51), rec);
    fdi::Recording measured = *rec;
    long epochs = rec->epochs;
    const double duration_s = opt_.duration_s > 0 ? opt_.duration_s : sc_.duration_s;
    if (duration_s > 0) epochs = std::min(epochs, static_cast<long>(std::llround(duration_s * rec->sample_rate_hz)));
    measured.epochs = epochs;
    for (long k = 0; k < epochs; ++k) {
      const std::vector<double>& v = src.at(k, static_cast<double>(k) * dt);
      for (std::size_t u = 0; u < g.group.units.size(); ++u) {
        double* dst = measured.at(k, static_cast<int>(u));
        for (int a = 0; a < 3; ++a) dst[a] = v[static_cast<std::size_t>(g.group.units[u].first_channel + a)];
      }
    }
    epochs_total = std::max(epochs_total, epochs);
    fdi::RetimeSpec spec;
    if (opt_.unit_rate_min_hz > 0) {
      spec.rate_min_hz = opt_.unit_rate_min_hz;
      spec.rate_max_hz = opt_.unit_rate_max_hz;
    }
    const std::uint64_t seed = fdi::derive_seed(sc_.seed, gi, 0xC1);
    std::vector<fdi::UnitClock> clocks = fdi::draw_unit_clocks(spec, static_cast<int>(g.group.units.size()), seed);
    if (!opt_.unit_clocks) {  // the grid's instants, nothing drawn
      spec = fdi::RetimeSpec{};
      spec.jitter_ms = spec.delivery_ms = 0.0;
      spec.drop_probability = spec.late_probability = spec.bad_sample_probability = 0.0;
      for (auto& c : clocks) c = fdi::UnitClock{rec->sample_rate_hz, 0.0, 0.0, 1};
    }
    const bool rate = g.quantity == fdi::config::Quantity::angular_rate;
    for (std::size_t u = 0; u < g.group.units.size(); ++u, ++flat) {
      const std::size_t wi = ros2_writer_of_[flat];
      TopicClock& tc = topic_clock[wi];
      if (!tc.drawn) tc = {true, clocks[u], seed};
      if (frames[wi].empty()) frames[wi] = g.group.units[u].name;
      const fdi::UnitClock& c = tc.clock;
      spdlog::info("group {}: unit {} on {}: {:.1f} Hz, phase {:.2f} ms, drift {:+.0f} ppm, bursts of {}", g.id, g.group.units[u].name,
                   ros2_topics_[wi], c.rate_hz, c.phase_s * 1e3, c.drift_ppm, c.burst);
      for (const fdi::StampedUnitSample& s : fdi::unit_samples(measured, static_cast<int>(u), rec->sample_rate_hz, c, spec, tc.seed, t0_wall_ns)) {
        // the paired unit's sample of the same instant joins its message; any other sample (a
        // repeated stamp the clock made, one of a unit alone on its topic) is a message of its own
        const auto key = std::make_pair(wi, s.stamp_ns);
        const auto it = msg_at.find(key);
        std::size_t at = msgs.size();
        if (it != msg_at.end() && !(rate ? msgs[it->second].has_w : msgs[it->second].has_a)) {
          at = it->second;
        } else {
          msgs.push_back({s.arrival_ns, wi, s.stamp_ns, {}, {}, false, false});
          if (it == msg_at.end()) msg_at.emplace(key, at);
        }
        Msg& m = msgs[at];
        (rate ? m.w : m.a) = {s.v[0], s.v[1], s.v[2]};
        (rate ? m.has_w : m.has_a) = true;
      }
    }
  }
  std::stable_sort(msgs.begin(), msgs.end(), [](const Msg& a, const Msg& b) { return a.arrival_ns < b.arrival_ns; });

  // discovery: each unit's topic read by --wait-readers readers (or the scenario's start delay)
  const auto t_wait = std::chrono::steady_clock::now();
  auto fewest = [&] {
    int n = 1 << 30;
    for (DataWriter* w : ros2_writers_) {
      PublicationMatchedStatus st;
      w->get_publication_matched_status(st);
      n = std::min(n, st.current_count);
    }
    return n;
  };
  while (!stop_.load()) {
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wait).count();
    if (opt_.wait_readers > 0 ? (fewest() >= opt_.wait_readers && waited >= 0.2) || waited > wait_limit_s() : waited >= sc_.start_delay_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (opt_.wait_readers > 0 && fewest() < opt_.wait_readers && !stop_.load()) {
    std::cerr << fmt::format("fdi-sim: a ROS 2 IMU topic had {} of {} readers after {:.0f} s on domain {}; nothing published",
                             fewest(), opt_.wait_readers, wait_limit_s(), opt_.domain)
              << std::endl;
    return 1;
  }
  // the stamps start at t0_wall_ns; later than planned after the wait: all shifted alike
  const std::int64_t shift_ns = std::max<std::int64_t>(0, fd::wall_ns() + 50'000'000 - t0_wall_ns);
  if (!opt_.quiet)
    spdlog::info("scenario '{}': {} unit(s) as ROS 2 IMU drivers ({} QoS{}), {} samples, {:.1f} s", sc_.name, ros2_writers_.size(),
                 opt_.ros2_reliable ? "ROS 2's default" : "sensor-data", opt_.unit_clocks ? ", each on its own clock" : "", msgs.size(),
                 static_cast<double>(epochs_total) / (sc_.groups.empty() ? 1.0 : recordings_[0] ? recordings_[0]->sample_rate_hz : 1.0));
  // (also with --quiet: what a test needs to place the recording's instants on the wall clock)
  spdlog::info("the recordings' epoch 0 is stamped {} ns (ROS 2 time); epoch k at {} ns + k / rate", t0_wall_ns + shift_ns,
                 t0_wall_ns + shift_ns);
  sensor_msgs::msg::dds_::Imu_ m;
  m.orientation().w(1.0);
  m.orientation_covariance()[0] = -1.0;  // no orientation
  const auto steady0 = std::chrono::steady_clock::now();
  const std::int64_t wall0 = fd::wall_ns();
  std::int64_t last_report_s = -1;
  std::size_t i = 0;
  for (; i < msgs.size() && !stop_.load(); ++i) {
    const Msg& x = msgs[i];
    const std::int64_t due_wall = x.arrival_ns + shift_ns;
    std::this_thread::sleep_until(steady0 + std::chrono::nanoseconds(due_wall - wall0));
    const std::int64_t stamp = x.stamp_ns + shift_ns;
    m.header().stamp().sec(static_cast<std::int32_t>(stamp / 1'000'000'000));
    m.header().stamp().nanosec(static_cast<std::uint32_t>(stamp % 1'000'000'000));
    m.header().frame_id(frames[x.writer]);
    // what it does not give: zero, its covariance's [0] = -1 (REP 145)
    m.angular_velocity().x(fdi::units::deg_to_rad(x.w[0]));
    m.angular_velocity().y(fdi::units::deg_to_rad(x.w[1]));
    m.angular_velocity().z(fdi::units::deg_to_rad(x.w[2]));
    m.angular_velocity_covariance()[0] = x.has_w ? 0.0 : -1.0;
    m.linear_acceleration().x(x.a[0]);
    m.linear_acceleration().y(x.a[1]);
    m.linear_acceleration().z(x.a[2]);
    m.linear_acceleration_covariance()[0] = x.has_a ? 0.0 : -1.0;
    if (!ros2_writers_[x.writer]->write(&m)) ++write_failures_;
    const std::int64_t second = (due_wall - t0_wall_ns - shift_ns) / 1'000'000'000;
    if (!opt_.quiet && second != last_report_s) {
      last_report_s = second;
      spdlog::info("t = {:>5} s  sample {:>8} / {}", second, i, msgs.size());
    }
  }
  if (!opt_.quiet) spdlog::info("published {} ROS 2 IMU samples{}", i, stop_.load() ? " (interrupted)" : "");
  if (write_failures_ > 0) spdlog::warn("{} sample(s) could not be written", write_failures_);
  for (DataWriter* w : ros2_writers_) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1.0));
  return 0;
}

int SimApp::total_channels(const std::vector<GroupSource>& s) {
  int n = 0;
  for (const auto& g : s) n += g.channels();
  return n;
}
void SimApp::write(fdi::msg::Sample& m, const std::string& group, int channel, std::uint64_t epoch, fdi::msg::Quantity q, double value,
           std::int64_t timestamp_ns) {
  m.group_id(group);
  m.channel_id(static_cast<std::uint16_t>(channel));
  m.epoch(epoch);
  m.quantity(q);
  m.value(value);
  m.timestamp_ns(timestamp_ns);
  if (!writer_->write(&m)) ++write_failures_;  // KEEP_ALL: a reader that stopped acking for 2 s
}
void SimApp::write_unit(fdi::msg::UnitSample& m, const std::string& group, int unit, std::uint64_t epoch, fdi::msg::Quantity q,
                const double* xyz, std::int64_t timestamp_ns) {
  m.group_id(group);
  m.unit_id(static_cast<std::uint16_t>(unit));
  m.epoch(epoch);
  m.quantity(q);
  m.value({xyz[0], xyz[1], xyz[2]});
  m.timestamp_ns(timestamp_ns);
  if (!unit_writer_->write(&m)) ++write_failures_;
}

/// --replay FILE.mcap: the fdi/sample and fdi/unit_sample messages of a recording (fdi-monitor
/// --record-samples) published again as they were, epochs and values untouched, at the pace they
/// were received (log_time) or, --fast, as fast as the readers take them; their timestamps moved
/// by one offset so that the first is now.
int SimApp::run_replay() {
  fdi::mcap::McapReader reader(opt_.replay_path);
  struct Item {
    std::uint64_t log_ns;
    bool unit;
    fdi::msg::Sample sample;
    fdi::msg::UnitSample unit_sample;
  };
  std::vector<Item> items;
  std::map<std::string, long> skipped;  // the recording's other topics, by DDS topic
  fdi::msg::SamplePubSubType sample_type;
  fdi::msg::UnitSamplePubSubType unit_type;
  fdi::mcap::McapMessage msg;
  while (reader.next(msg)) {
    const fdi::mcap::McapChannel& ch = reader.channels().at(msg.channel_id);
    const auto t = ch.metadata.find("dds_topic");
    const std::string topic = t != ch.metadata.end() ? t->second : ch.topic;
    const bool unit = topic == fd::kUnitSampleTopic;
    if (!unit && topic != fd::kSampleTopic) {
      ++skipped[topic];
      continue;
    }
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(msg.data.size()));
    std::memcpy(payload.data, msg.data.data(), msg.data.size());
    payload.length = static_cast<std::uint32_t>(msg.data.size());
    Item it{msg.log_time_ns, unit, {}, {}};
    const bool ok = unit ? unit_type.deserialize(&payload, &it.unit_sample) : sample_type.deserialize(&payload, &it.sample);
    if (!ok) throw fdi::mcap::McapError(opt_.replay_path + ": a message of " + ch.topic + " that does not decode as " + topic + "'s type");
    items.push_back(std::move(it));
  }
  for (const auto& [topic, n] : skipped) spdlog::info("replay: {} message(s) of {} not published (outputs, not inputs)", n, topic);
  if (items.empty())
    throw fdi::mcap::McapError(opt_.replay_path + " holds no fdi/sample or fdi/unit_sample message (record them with fdi-monitor --record-samples)");
  if (!reader.complete()) spdlog::warn("replay: {} ends before its footer (a recorder killed?): replaying its {} whole samples", opt_.replay_path, items.size());
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.log_ns < b.log_ns; });
  if (!wait_for_sample_readers(0.0)) return 1;
  const bool real_time = !opt_.fast;
  const std::uint64_t first_ns = items.front().log_ns;
  const double span_s = static_cast<double>(items.back().log_ns - first_ns) * 1e-9;
  if (!opt_.quiet)
    spdlog::info("replay of {}: {} sample message(s) over {:.1f} s, {}", opt_.replay_path, items.size(), span_s,
                 real_time ? "at the pace they were received" : "as fast as possible");
  const auto t0 = std::chrono::steady_clock::now();
  // one offset for every timestamp: the first sample's is now, their spacing kept
  const std::int64_t first_stamp_ns = items.front().unit ? items.front().unit_sample.timestamp_ns() : items.front().sample.timestamp_ns();
  const std::int64_t shift_ns = fd::wall_ns() - first_stamp_ns;
  long last_report = -1;
  std::size_t i = 0;
  for (; i < items.size() && !stop_.load(); ++i) {
    Item& it = items[i];
    const auto at = std::chrono::nanoseconds(static_cast<std::int64_t>(it.log_ns - first_ns));
    if (real_time) std::this_thread::sleep_until(t0 + at);
    if (const std::int64_t stalled_ns = stall_clock_.take_stall_past(domain_->announced_lease_ms())) rejoin(stalled_ns);
    bool ok = true;
    if (it.unit) {
      it.unit_sample.timestamp_ns(it.unit_sample.timestamp_ns() + shift_ns);
      ok = unit_writer_->write(&it.unit_sample);
    } else {
      it.sample.timestamp_ns(it.sample.timestamp_ns() + shift_ns);
      ok = writer_->write(&it.sample);
    }
    if (!ok) ++write_failures_;
    const long second = static_cast<long>(std::chrono::duration<double>(at).count());
    if (!opt_.quiet && real_time && second != last_report) {
      last_report = second;
      spdlog::info("t = {:>5} s  sample {:>8} / {}", second, i, items.size());
    }
  }
  if (!opt_.quiet) spdlog::info("replayed {} of {} sample message(s){}", i, items.size(), stop_.load() ? " (interrupted)" : "");
  if (write_failures_ > 0) spdlog::warn("{} sample(s) could not be written (a reader stopped acknowledging)", write_failures_);
  for (DataWriter* w : {writer_, unit_writer_})
    if (w) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2.0));
  return 0;
}

/// Loads each group's recording, logging what the loader found; RecordingError names the file.
std::vector<std::optional<fdi::Recording>> load_recordings(const fdi::config::ScenarioConfig& sc) {
  std::vector<std::optional<fdi::Recording>> out(sc.groups.size());
  for (std::size_t i = 0; i < sc.groups.size(); ++i) {
    const auto& g = sc.groups[i];
    if (!g.recording) continue;
    out[i] = fdi::recording::load_recording(g.recording->format, g.recording->path, g.quantity);  // rate or specific force columns
    const fdi::Recording& r = *out[i];
    spdlog::info("group {}: recording {} ({}), format {}: {} epochs at {} Hz ({:.1f} s)", g.id, r.name, r.source,
                 g.recording->format.name, r.epochs, r.sample_rate_hz, r.duration_s());
    std::istringstream lines(fdi::recording::describe(r));
    for (std::string line; std::getline(lines, line);) spdlog::info("group {}:   {}", g.id, line);
    for (std::size_t u = 0; u < g.group.units.size() && u < r.unit_names.size(); ++u)
      spdlog::info("group {}: recording unit {} -> unit {} (unit_id {}, channel_id {}..{}), published {}", g.id, r.unit_names[u],
                   g.group.units[u].name, u, g.group.units[u].first_channel, g.group.units[u].first_channel + 2,
                   g.wire == fdi::config::WireMode::unit ? "as fdi/unit_sample" : "per channel on fdi/sample");
  }
  return out;
}

}  // namespace fdi::sim
