#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "fdi/config/group_config.hpp"
#include "fdi/runtime/group_monitor.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/simulation/sensor_model.hpp"

using namespace fdi;

namespace {

constexpr std::int64_t ms = 1'000'000;

GroupModel group(const std::string& name) {
  return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/" + name + ".yaml");
}

/// The simulator's side: every channel of a group (mains then helpers) for epoch k.
struct Source {
  Source(const GroupModel& g, std::uint64_t seed)
      : mains(g.h, g.sensors, g.dt_s(), seed),
        helpers(make_helper_array(g, g.dt_s(), seed + 1)),
        n_main(static_cast<int>(g.h.rows())),
        n_helper(g.helper_count),
        values(static_cast<std::size_t>(n_main + n_helper)) {}
  const std::vector<double>& at(long k, const Eigen::Vector3d& w) {
    mains.sample(k, w, values.data());
    helpers.sample(k, w, values.data() + n_main);
    return values;
  }
  SensorArray mains, helpers;
  int n_main, n_helper;
  std::vector<double> values;
};

AlignerConfig aligner() {
  AlignerConfig a;
  a.buffer_epochs = 16;
  a.timeout_ns = 50 * ms;
  a.stale_ns = 200 * ms;
  return a;
}

const Eigen::Vector3d kTruth(0.5, -0.25, 1.0);  // deg/s

/// Epoch k of every channel of src into the monitor at time t, then process.
void feed(GroupMonitor& m, Source& src, long k, std::int64_t t, std::vector<RecoveredEstimate>& out) {
  const auto& v = src.at(k, kTruth);
  for (int c = 0; c < src.n_main + src.n_helper; ++c)
    m.on_sample(c, static_cast<std::uint64_t>(k), v[static_cast<std::size_t>(c)], t, t);
  m.process(t, out);
}

/// Epochs a group's filters take before their first output.
std::size_t warmup_epochs(const GroupModel& g) {
  FdiPipeline p(g, nullptr);
  std::vector<double> z(16, 0.0);
  std::size_t n = 0;
  while (!p.step(static_cast<long>(n), z.data(), z.data()).ready) ++n;
  return n;
}

/// A five_main group without a strategy, already fed 100 healthy epochs (NOMINAL) from a source
/// of the given seed; k is the next epoch, t the time of the last one.
struct Running {
  explicit Running(std::uint64_t seed) : g(group("five_main")), m("gyro", g, nullptr, aligner()), src(g, seed) {
    for (; k < 100; ++k, t += 10 * ms) feed(m, src, k, t, out);
  }
  GroupModel g;
  GroupMonitor m;
  Source src;
  std::vector<RecoveredEstimate> out;
  std::int64_t t = 1000 * ms;
  long k = 0;
};

}  // namespace

// GIVEN a healthy 4-main group fed at 100 Hz, THEN it is NOMINAL and the estimate tracks the truth.
TEST_CASE("a healthy group is NOMINAL and its recovered estimate tracks the truth", "[monitor]") {
  const GroupModel g = group("four_main");
  GroupMonitor m("gyro", g, nullptr, aligner());
  Source src(g, 11);
  std::vector<RecoveredEstimate> out;
  std::int64_t t = 1000 * ms;
  CHECK(m.health(t).state == GroupState::stale);  // nothing heard yet
  for (long k = 0; k < 300; ++k, t += 10 * ms) {
    const auto& v = src.at(k, kTruth);
    for (int c = 0; c < 4; ++c) REQUIRE(m.on_sample(c, static_cast<std::uint64_t>(k), v[static_cast<std::size_t>(c)], t, t) == SampleVerdict::accepted);
    m.process(t, out);
  }
  REQUIRE(out.size() == 300 - warmup_epochs(g));
  for (const auto& e : out) CHECK((e.estimate - kTruth).norm() < 1e-3);
  CHECK(out.back().used_mask == 0xF);
  CHECK(out.back().epoch == 299 - static_cast<std::uint64_t>(m.pipeline().filter_delay_samples()));
  const GroupHealth& h = m.health(t);
  CHECK(h.state == GroupState::nominal);
  CHECK(h.can_detect);
  CHECK(h.rejected.total() == 0);
  for (const auto& c : h.channels) CHECK(c.state == ChannelState::ok);
}

// GIVEN a stream with every kind of bad sample mixed in, THEN each is counted under its reason,
// the channel shows SUSPECT with the reason bit, and no estimate is ever corrupted.
TEST_CASE("bad samples are counted and reported and never corrupt the estimate", "[monitor]") {
  const GroupModel g = group("four_main");
  GroupMonitor m("gyro", g, nullptr, aligner());
  Source src(g, 12);
  std::vector<RecoveredEstimate> out;
  std::int64_t t = 1000 * ms;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (long k = 0; k < 400; ++k, t += 10 * ms) {
    const auto& v = src.at(k, kTruth);
    const auto e = static_cast<std::uint64_t>(k);
    for (int c = 0; c < 4; ++c) {
      double x = v[static_cast<std::size_t>(c)];
      if (k == 100 && c == 1) x = nan;
      if (k == 150 && c == 2) x = inf;
      if (k == 160 && c == 2) x = -inf;
      if (k == 200 && c == 0) x = 1000.0;  // beyond the 343 deg/s range
      m.on_sample(c, e, x, t, t);
    }
    if (k == 250) m.on_sample(3, e, v[3], t, t);        // duplicate while buffered
    m.process(t, out);
    if (k == 260) m.on_sample(3, e, v[3], t, t);        // duplicate after processing
    if (k == 300) m.on_sample(0, e - 50, v[0], t, t);   // out of order
    if (k == 310) m.on_sample(7, e, 0.0, t, t);         // unknown channel
    if (k == 100) CHECK((m.health(t).channels[1].reasons & reason::nan) != 0);
    if (k == 100) CHECK(m.health(t).channels[1].state == ChannelState::suspect);
    // the epoch it left closes by the alignment timeout: the rejection says why, not a timeout
    if (k >= 100 && k <= 110) CHECK((m.health(t).channels[1].reasons & reason::timeout) == 0u);
  }
  const GroupHealth& h = m.health(t);
  CHECK(h.rejected.nan == 1);
  CHECK(h.rejected.inf == 2);
  CHECK(h.rejected.out_of_range == 1);
  CHECK(h.rejected.duplicate == 2);
  CHECK(h.rejected.out_of_order == 1);
  CHECK(h.rejected.unknown_channel == 1);
  CHECK(h.rejected.incomplete_epochs == 4);
  CHECK(h.channels[2].rejected == 2);
  CHECK(h.channels[3].rejected == 2);
  CHECK(h.state == GroupState::nominal);  // long after the last bad sample
  for (const auto& c : h.channels) CHECK(c.state == ChannelState::ok);
  // one estimate per epoch, each finite and close to the truth (the channel with a bad sample
  // sat out while its filter refilled)
  CHECK(out.size() == 400 - warmup_epochs(g));
  int with_three = 0;
  for (const auto& e : out) {
    REQUIRE(std::isfinite(e.estimate.norm()));
    CHECK((e.estimate - kTruth).norm() < 1e-3);
    with_three += e.used_mask != 0xF;
  }
  CHECK(with_three > 0);
  CHECK(with_three < 40);
}

// GIVEN the aux_sensor plugin, WHEN sensor 2 steps by 0.1 deg/s, THEN the group goes
// NOMINAL -> FAULT_DETECTED -> ISOLATED with channel 2 (index 1) isolated.
TEST_CASE("a step is detected, isolated and recovered through the monitor", "[monitor][isolation]") {
  const GroupModel g = group("aux_sensor");
  GroupMonitor m("gyro", g, make_strategy_factory(g)(), aligner());
  Source src(g, 13);
  FaultSpec f;
  f.channel = 1;
  f.onset_s = 3.0;
  f.magnitude_deg_s = 0.1;
  src.mains.add_fault(f, 13);
  std::vector<RecoveredEstimate> out;
  std::vector<GroupState> seen;
  std::int64_t t = 1000 * ms;
  for (long k = 0; k < 600; ++k, t += 10 * ms) {
    feed(m, src, k, t, out);
    if (m.changed_since_published(t) && (seen.empty() || seen.back() != m.health(t).state))
      seen.push_back(m.health(t).state);
  }
  const GroupHealth& h = m.health(t);
  CHECK(h.state == GroupState::isolated);
  CHECK(h.isolated_channel == 1);
  CHECK(h.channels[1].state == ChannelState::isolated);
  CHECK((h.channels[1].reasons & reason::isolated) != 0);
  CHECK(h.strategy == "aux_sensor");
  CHECK(h.isolation_delay_s >= 0.0);
  CHECK(h.isolation_delay_s < 2.0);
  CHECK(h.detection_epoch >= 300);
  CHECK_FALSE(h.can_detect);  // 3 mains left
  REQUIRE(seen.size() >= 3);
  CHECK(seen[seen.size() - 3] == GroupState::nominal);
  CHECK(seen[seen.size() - 2] == GroupState::fault_detected);
  CHECK(seen.back() == GroupState::isolated);
  CHECK(out.back().used_mask == 0xD);
  CHECK((out.back().estimate - kTruth).norm() < 1e-3);
}

// GIVEN a running group, WHEN the source dies in the middle of an epoch (one channel of five
// sent), THEN the alignment timeout closes that epoch, the group can no longer estimate (STALE)
// and the health says why before any channel is stale: the four missing channels carry
// REASON_TIMEOUT, and once samples come again, REASON_WARMING_UP while their filters refill.
TEST_CASE("a source dying mid-epoch: STALE with the missing channels' reasons, before the deadline", "[monitor]") {
  Running r(15);
  GroupMonitor& m = r.m;
  Source& src = r.src;
  std::vector<RecoveredEstimate>& out = r.out;
  std::int64_t& t = r.t;
  long& k = r.k;
  REQUIRE(m.health(t).state == GroupState::nominal);
  const auto& v = src.at(k, kTruth);
  m.on_sample(0, static_cast<std::uint64_t>(k), v[0], t, t);  // the last sample it sent
  t += 60 * ms;                                              // past the 50 ms alignment timeout
  m.process(t, out);
  const GroupHealth& h = m.health(t);
  CHECK(h.rejected.incomplete_epochs == 1);
  CHECK(h.state == GroupState::stale);
  CHECK(h.channels[0].reasons == 0u);
  for (int c = 1; c < 5; ++c) {
    INFO("channel " << c);
    CHECK(h.channels[static_cast<std::size_t>(c)].state == ChannelState::ok);  // 60 ms < the 200 ms deadline
    CHECK((h.channels[static_cast<std::size_t>(c)].reasons & reason::timeout) != 0);
  }
  ++k;  // it comes back: the four refill their filters, the group waits for them
  t += 10 * ms;
  feed(m, src, k, t, out);
  const GroupHealth& back = m.health(t);
  CHECK(back.state == GroupState::stale);
  for (int c = 1; c < 5; ++c) CHECK(back.channels[static_cast<std::size_t>(c)].reasons == reason::warming_up);
  for (int i = 0; i < 20; ++i) feed(m, src, ++k, t += 10 * ms, out);
  CHECK(m.health(t).state == GroupState::nominal);
  for (const auto& ch : m.health(t).channels) CHECK(ch.reasons == 0u);
}

// GIVEN a running group, WHEN one channel stops, THEN it turns STALE and the group DEGRADED
// without waiting on it; WHEN every channel stops, THEN the group is STALE; WHEN the source
// restarts from epoch 0, THEN the group is NOMINAL again.
TEST_CASE("silent channels turn STALE, never block, and a restarted source brings the group back", "[monitor]") {
  const GroupModel g = group("five_main");
  GroupMonitor m("gyro", g, nullptr, aligner());
  Source src(g, 14);
  std::vector<RecoveredEstimate> out;
  std::int64_t t = 1000 * ms;
  long k = 0;
  auto feed = [&](long epochs, int skip_channel) {
    for (long i = 0; i < epochs; ++i, ++k, t += 10 * ms) {
      const auto& v = src.at(k, kTruth);
      for (int c = 0; c < 5; ++c)
        if (c != skip_channel) m.on_sample(c, static_cast<std::uint64_t>(k), v[static_cast<std::size_t>(c)], t, t);
      m.process(t, out);
    }
  };
  feed(100, -1);
  CHECK(m.health(t).state == GroupState::nominal);
  const std::size_t before = out.size();
  feed(100, 4);  // channel 5 silent for 1 s
  CHECK(m.health(t).channels[4].state == ChannelState::stale);
  CHECK((m.health(t).channels[4].reasons & reason::timeout) != 0);
  CHECK(m.health(t).state == GroupState::degraded);
  CHECK(m.health(t).can_detect);  // 4 mains still detect
  CHECK(out.size() - before >= 95);  // the others were not held up
  CHECK(out.back().used_mask == 0xF);
  t += 150 * ms;
  m.on_channel_lost(3, reason::lost_timeout, t);  // as the transport reports (it filters its false ones)
  CHECK(m.health(t).channels[3].state == ChannelState::stale);
  CHECK((m.health(t).channels[3].reasons & reason::lost_timeout) != 0);
  t += 500 * ms;  // everything silent
  m.process(t, out);
  CHECK(m.health(t).state == GroupState::stale);
  k = 0;  // the source restarts
  feed(100, -1);
  CHECK(m.health(t).state == GroupState::nominal);
  CHECK(out.back().input_epoch == 99);
  CHECK(out.back().used_mask == 0x1F);
}

// GIVEN a running group whose source dies, WHEN our own staleness timer makes every channel
// STALE (reason timeout) before the DDS deadline listener reports, THEN the late deadline miss,
// and later the lost liveliness, are each news to publish though no state changed; reasons that
// say nothing new (the same miss again) are not. (The race seen in dds.killed_simulator_*.)
TEST_CASE("a deadline miss or lost writer reported after the channel is STALE is published", "[monitor]") {
  Running r(16);
  GroupMonitor& m = r.m;
  std::int64_t& t = r.t;
  REQUIRE(m.changed_since_published(t));  // the first publication
  REQUIRE(m.last_health().state == GroupState::nominal);
  t += 210 * ms;  // silent past the 200 ms deadline: our timer first
  m.process(t, r.out);
  REQUIRE(m.changed_since_published(t));
  REQUIRE(m.last_health().state == GroupState::stale);
  for (const auto& ch : m.last_health().channels) REQUIRE(ch.reasons == reason::timeout);
  CHECK_FALSE(m.changed_since_published(t + 5 * ms));
  t += 5 * ms;  // then the DDS deadline listener, channel by channel
  m.on_channel_lost(0, reason::lost_timeout, t);
  CHECK(m.changed_since_published(t));
  CHECK(m.last_health().state == GroupState::stale);
  CHECK(m.last_health().channels[0].reasons == reason::lost_timeout);
  CHECK(m.last_health().channels[1].reasons == reason::timeout);
  m.on_channel_lost(0, reason::lost_timeout, t + ms);  // the same news again
  CHECK_FALSE(m.changed_since_published(t + ms));
  for (int c = 1; c < 5; ++c) m.on_channel_lost(c, reason::lost_timeout, t + 2 * ms);
  CHECK(m.changed_since_published(t + 2 * ms));
  t += 800 * ms;  // the writer's liveliness lease ends
  for (int c = 0; c < 5; ++c) m.on_channel_lost(c, reason::writer_gone, t);
  CHECK(m.changed_since_published(t));
  for (const auto& ch : m.last_health().channels) CHECK(ch.reasons == (reason::lost_timeout | reason::writer_gone));
  CHECK_FALSE(m.changed_since_published(t + 100 * ms));
  // the source restarts: the lost reasons clear with the first sample of each channel
  for (long k = 0; k < 100; ++k) feed(m, r.src, k, t += 10 * ms, r.out);
  CHECK(m.changed_since_published(t));
  CHECK(m.last_health().state == GroupState::nominal);
  for (const auto& ch : m.last_health().channels) CHECK(ch.reasons == 0u);
}

// GIVEN the 4 mains + 12-member cluster with parity_glr behind the monitor, WHEN member 3 steps
// by 0.25 deg/s at 8 s, THEN health shows that member ISOLATED (reason helper_fault), the other
// members and the mains OK, the group DEGRADED (a helper lost), and no main isolated.
TEST_CASE("health reports a cluster member excluded by the strategy", "[monitor][cluster]") {
  const GroupModel g = group("parity_glr_cluster");
  GroupMonitor m("gyro", g, make_strategy_factory(g)(), aligner());
  Source src(g, 31);
  FaultSpec f;
  f.channel = 2;
  f.onset_s = 8.0;
  f.magnitude_deg_s = 0.25;
  src.helpers.add_fault(f, 32);
  std::vector<RecoveredEstimate> out;
  std::int64_t t = 1000 * ms;
  for (long k = 0; k < 1000; ++k, t += 10 * ms) {
    feed(m, src, k, t, out);
    if (k == 790) REQUIRE(m.health(t).state == GroupState::nominal);  // before the fault
  }
  const GroupHealth& h = m.health(t);
  CHECK(h.state == GroupState::degraded);
  CHECK(h.isolated_channels.empty());
  for (int c = 0; c < 16; ++c) {
    INFO("channel " << c);
    const auto& ch = h.channels[static_cast<std::size_t>(c)];
    if (c == 4 + 2) {
      CHECK(ch.state == ChannelState::isolated);
      CHECK((ch.reasons & reason::helper_fault) != 0);
    } else {
      CHECK(ch.state == ChannelState::ok);
    }
  }
}

// GIVEN parity_glr behind the monitor, WHEN sensor 2 steps by 0.0075 deg/s at 8 s (epoch 800),
// THEN after the isolation health carries the fault estimate: a step in channel 1, its onset
// epoch and time (the samples' clock), its size.
TEST_CASE("health carries the strategy's fault estimate, onset time included", "[monitor][estimate]") {
  const GroupModel g = group("parity_glr");
  GroupMonitor m("gyro", g, make_strategy_factory(g)(), aligner());
  Source src(g, 41);
  FaultSpec f;
  f.channel = 1;
  f.onset_s = 8.0;
  f.magnitude_deg_s = 0.0075;
  src.mains.add_fault(f, 42);
  std::vector<RecoveredEstimate> out;
  const std::int64_t t0 = 1000 * ms;
  std::int64_t t = t0;
  for (long k = 0; k < 1000; ++k, t += 10 * ms) {
    feed(m, src, k, t, out);
    if (k == 790) REQUIRE(m.health(t).fault.channel == -1);  // nothing estimated before the fault
  }
  const GroupHealth& h = m.health(t);
  REQUIRE(h.isolated_channels.size() == 1);
  CHECK(h.isolated_channel == 1);
  CHECK(h.fault.channel == 1);
  CHECK(h.fault.kind == FaultClass::step);
  CHECK(h.fault.onset_k >= 799);
  CHECK(h.fault.onset_k <= 801);
  CHECK(std::abs(h.fault_onset_timestamp_ns - (t0 + 800 * 10 * ms)) <= 10 * ms);
  CHECK(h.fault.magnitude == Approx(0.0075).epsilon(0.05));
}

TEST_CASE("the recovered estimate's covariance is the noise seen through the geometry", "[group_monitor][covariance]") {
  // The residual of the channels in use holds their noise and the part of their biases the
  // estimate cannot absorb: sigma^2 (H^T H)^-1 is then the size of the estimate's error about
  // the truth (noise and biases), not only of its spread about its own mean.
  Running r(31);
  r.out.clear();
  for (int i = 0; i < 3000; ++i, ++r.k, r.t += 10 * ms) feed(r.m, r.src, r.k, r.t, r.out);
  REQUIRE(r.out.size() > 2500);
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero(), error = Eigen::Matrix3d::Zero();
  for (const auto& e : r.out) {
    predicted += e.covariance_deg2_s2;
    error += (e.estimate - kTruth) * (e.estimate - kTruth).transpose();
  }
  predicted /= static_cast<double>(r.out.size());
  error /= static_cast<double>(r.out.size());
  double p_trace = 0.0, e_trace = 0.0;
  for (int a = 0; a < 3; ++a) {
    INFO("axis " << a << ": predicted " << predicted(a, a) << ", mean squared error " << error(a, a));
    CHECK(predicted(a, a) > 0.0);
    p_trace += predicted(a, a);
    e_trace += error(a, a);
  }
  INFO("trace: predicted " << p_trace << ", mean squared error " << e_trace);
  CHECK(p_trace / e_trace > 0.33);
  CHECK(p_trace / e_trace < 3.0);
  CHECK((predicted - predicted.transpose()).norm() < 1e-12 * predicted.norm());
}
