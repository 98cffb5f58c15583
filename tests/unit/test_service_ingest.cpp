// The ingest's transport-neutral parts (bounded queue, which loss reports to believe, a unit
// sample's channels) and, over Fast DDS in this process (domains 170 and 193), samples, unit
// samples and unknown groups becoming events and counters.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <thread>

#include "fdi/dds/domain.hpp"
#include "fdi/service/engine.hpp"
#include "fdi/config/group_config.hpp"
#include "ingest.hpp"
#include "ingest_queue.hpp"

using namespace fdi;
using fdi::service::Event;
using fdi::service::EventQueue;

namespace {
constexpr std::int64_t ms = 1'000'000;
}

SCENARIO("a deadline miss for a channel heard from within half the deadline is not believed", "[service][ingest]") {
  const std::int64_t deadline = 200 * ms, now = 10'000 * ms;
  GIVEN("a channel heard from 10 ms ago") {
    THEN("a deadline miss is dropped, a lost writer is not") {
      CHECK_FALSE(service::believable_loss(reason::lost_timeout, true, now - 10 * ms, now, deadline));
      CHECK(service::believable_loss(reason::writer_gone, true, now - 10 * ms, now, deadline));
    }
  }
  GIVEN("a channel silent for half the deadline or more, or never heard") {
    THEN("the deadline miss is believed") {
      CHECK(service::believable_loss(reason::lost_timeout, true, now - 100 * ms, now, deadline));
      CHECK(service::believable_loss(reason::lost_timeout, true, now - 150 * ms, now, deadline));
      CHECK(service::believable_loss(reason::lost_timeout, false, 0, now, deadline));
    }
  }
}

SCENARIO("the event queue is bounded: the oldest samples go, counted", "[service][ingest]") {
  GIVEN("a queue of 4") {
    EventQueue q(4);
    WHEN("6 samples arrive before the worker drains") {
      std::vector<Event> got(3);
      for (int i = 0; i < 3; ++i) got[static_cast<std::size_t>(i)].epoch = static_cast<std::uint64_t>(i);
      q.push(got);
      for (int i = 0; i < 3; ++i) got[static_cast<std::size_t>(i)].epoch = static_cast<std::uint64_t>(3 + i);
      q.push(got);
      std::vector<Event> out;
      q.drain(out, std::chrono::milliseconds(0));
      THEN("the newest 4 are kept in order and 2 counted as overrun") {
        REQUIRE(out.size() == 4);
        for (std::size_t i = 0; i < 4; ++i) CHECK(out[i].epoch == 2 + i);
        CHECK(q.overrun() == 2);
      }
    }
    WHEN("nothing arrives") {
      std::vector<Event> out(1);
      const auto t0 = std::chrono::steady_clock::now();
      q.drain(out, std::chrono::milliseconds(30));
      THEN("drain waits, then returns nothing") {
        CHECK(out.empty());
        CHECK(std::chrono::steady_clock::now() - t0 >= std::chrono::milliseconds(25));
      }
    }
  }
}

TEST_CASE("the ingest turns fdi/sample into events and counts unknown groups (DDS, domain 170)", "[service][ingest][dds]") {
  fdi::dds::Domain domain(170, "fdi-test-ingest");
  fdi::dds::SampleQos q;
  q.deadline_ms = 1000;
  service::Ingest ingest(domain, {"gyro", "accel"}, q, {}, /*filter_groups=*/false);  // counts unknown groups
  auto* writer = domain.make_sample_writer(q);
  fdi::msg::Sample s;
  s.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
  // intra-process: the reader matches the writer of the same participant at once, but wait for it
  for (int i = 0; i < 200; ++i) {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (int k = 0; k < 3; ++k) {
    s.group_id("accel");
    s.channel_id(1);
    s.epoch(static_cast<std::uint64_t>(k));
    s.value(0.5 + k);
    s.timestamp_ns(1000 + k);
    REQUIRE(writer->write(&s));
  }
  s.group_id("not_ours");
  REQUIRE(writer->write(&s));
  std::vector<Event> events, all;
  for (int i = 0; i < 200 && (all.size() < 3 || ingest.counters().unknown_group < 1); ++i) {
    ingest.drain(events, std::chrono::milliseconds(10));
    all.insert(all.end(), events.begin(), events.end());
  }
  REQUIRE(all.size() == 3);
  for (int k = 0; k < 3; ++k) {
    const Event& e = all[static_cast<std::size_t>(k)];
    CHECK(e.kind == Event::Kind::sample);
    CHECK(e.group == 1);
    CHECK(e.channel == 1);
    CHECK(e.epoch == static_cast<std::uint64_t>(k));
    CHECK(e.value == 0.5 + k);
    CHECK(e.timestamp_ns == 1000 + k);
    CHECK(e.arrival_ns > 0);
  }
  CHECK(ingest.counters().unknown_group == 1);
  CHECK(ingest.counters().last_unknown_group == "not_ours");
  CHECK(ingest.counters().overrun == 0);
}

namespace {

/// A service config with one group "imu" of four 3-axis units (12 channels, turned apart so that
/// no two units' axes coincide) and no isolation strategy, for the unit-sample mapping.
config::ServiceConfig unit_service_config() {
  config::ServiceConfig cfg;
  cfg.heartbeat_ms = 1000;
  cfg.alignment.buffer_epochs = 16;
  cfg.alignment.timeout_ns = 50 * ms;
  cfg.alignment.stale_ns = 200 * ms;
  config::ServiceGroup g;
  g.id = "imu";
  g.group = config::parse_group(R"(group:
  name: four_units
  sample_rate_hz: 100
  units:
    - {name: a, rotation_deg: [0, 0, 0], model: {name: m, bias_initial_sigma_deg_s: 0, noise_sigma_deg_s: 0.01, bias_rw_sigma_deg_s: 0, range_deg_s: 100}}
    - {name: b, rotation_deg: [10, 20, 30], model: {name: m, bias_initial_sigma_deg_s: 0, noise_sigma_deg_s: 0.01, bias_rw_sigma_deg_s: 0, range_deg_s: 100}}
    - {name: c, rotation_deg: [40, -25, 65], model: {name: m, bias_initial_sigma_deg_s: 0, noise_sigma_deg_s: 0.01, bias_rw_sigma_deg_s: 0, range_deg_s: 100}}
    - {name: d, rotation_deg: [-35, 50, -80], model: {name: m, bias_initial_sigma_deg_s: 0, noise_sigma_deg_s: 0.01, bias_rw_sigma_deg_s: 0, range_deg_s: 100}}
)",
                                "units.yaml");
  cfg.groups.push_back(g);
  return cfg;
}

fdi::UnitLayout layout_of(const GroupModel& g) {
  fdi::UnitLayout l;
  for (const auto& u : g.units) l.push_back(u.first_channel);
  return l;
}

}  // namespace

SCENARIO("a unit sample becomes its unit's three channels, each through the per-channel checks", "[service][ingest]") {
  const config::ServiceConfig cfg = unit_service_config();
  const fdi::UnitLayout layout = layout_of(cfg.groups[0].group);
  REQUIRE(layout == fdi::UnitLayout{0, 3, 6, 9});
  GIVEN("unit 2 (c) at epoch 7") {
    std::vector<Event> out;
    service::append_unit_events(0, layout, 2, 7, {0.5, -1.5, 2.5}, 1234, 99, out);
    THEN("three sample events on channels 6, 7, 8 carry x, y, z") {
      REQUIRE(out.size() == 3);
      for (int a = 0; a < 3; ++a) {
        const Event& e = out[static_cast<std::size_t>(a)];
        CHECK(e.kind == Event::Kind::sample);
        CHECK(e.group == 0);
        CHECK(e.channel == 6 + a);
        CHECK(e.epoch == 7);
        CHECK(e.timestamp_ns == 1234);
        CHECK(e.arrival_ns == 99);
      }
      CHECK(out[0].value == 0.5);
      CHECK(out[1].value == -1.5);
      CHECK(out[2].value == 2.5);
    }
  }
  GIVEN("a unit id the group does not have") {
    std::vector<Event> out;
    service::append_unit_events(0, layout, 4, 7, {0.5, -1.5, 2.5}, 1234, 99, out);
    THEN("one event on no channel") {
      REQUIRE(out.size() == 1);
      CHECK(out[0].channel == -1);
    }
  }
  GIVEN("an engine running the group, fed unit 0 per channel and units 1-3 per unit") {
    service::Engine engine(cfg);
    service::EngineOutput out;
    service::IngestCounters counters;
    std::int64_t t = 5000 * ms;
    const Eigen::Vector3d w(1.0, -2.0, 3.0);  // deg/s, body frame
    const Eigen::VectorXd truth = cfg.groups[0].group.h * w;  // per channel
    auto unit_truth = [&](int u) { return std::array<double, 3>{truth(3 * u), truth(3 * u + 1), truth(3 * u + 2)}; };
    auto feed = [&](long k, int unit, std::array<double, 3> v) {
      std::vector<Event> ev;
      service::append_unit_events(0, layout, unit, static_cast<std::uint64_t>(k), v, t, t, ev);
      for (const Event& e : ev) engine.consume(e);
    };
    auto epoch = [&](long k, int bad_unit = -1, std::array<double, 3> bad = {}) {
      for (int c = 0; c < 3; ++c) {
        Event e;
        e.group = 0;
        e.channel = c;
        e.epoch = static_cast<std::uint64_t>(k);
        e.value = truth(c);
        e.timestamp_ns = t;
        e.arrival_ns = t;
        engine.consume(e);
      }
      for (int u = 1; u < 4; ++u) feed(k, u, u == bad_unit ? bad : unit_truth(u));
      out.clear();
      engine.step(t, counters, out);
      t += 10 * ms;
    };
    long k = 0;
    for (; k < 50; ++k) epoch(k);
    const GroupHealth& h = engine.monitor(0).last_health();
    REQUIRE(h.state == GroupState::nominal);
    REQUIRE(h.rejected.total() == 0);
    REQUIRE(h.rejected.incomplete_epochs == 0);
    WHEN("unit 2 sends NaN on y, unit 3 +Inf on x and beyond its range on z, and a unit id 7 arrives") {
      epoch(k++, 2, {truth(6), std::nan(""), truth(8)});
      epoch(k++, 3, {std::numeric_limits<double>::infinity(), truth(10), 1000.0});
      feed(k, 7, {0.0, 0.0, 0.0});
      epoch(k++);
      THEN("each is counted on its own channel, the unknown unit as unknown_channel") {
        const GroupHealth& r = engine.monitor(0).last_health();
        CHECK(r.rejected.nan == 1);
        CHECK(r.rejected.inf == 1);
        CHECK(r.rejected.out_of_range == 1);
        CHECK(r.rejected.unknown_channel == 1);
        for (int c = 0; c < 12; ++c) {
          const std::uint64_t expected = c == 7 || c == 9 || c == 11 ? 1 : 0;
          CHECK(r.channels[static_cast<std::size_t>(c)].rejected == expected);
        }
      }
    }
    WHEN("unit 1 repeats an epoch it sent, and sends one already processed") {
      feed(k, 1, unit_truth(1));  // k not yet processed: a duplicate of the one epoch(k) sends
      epoch(k++);
      feed(k - 10, 1, unit_truth(1));
      epoch(k++);
      THEN("each axis is counted: 3 duplicates, 3 out of order, on channels 3-5 only") {
        const GroupHealth& r = engine.monitor(0).last_health();
        CHECK(r.rejected.duplicate == 3);
        CHECK(r.rejected.out_of_order == 3);
        for (int c = 0; c < 12; ++c) CHECK(r.channels[static_cast<std::size_t>(c)].rejected == (c >= 3 && c <= 5 ? 2U : 0U));
      }
    }
  }
}

TEST_CASE("the ingest turns fdi/unit_sample into channel events and unit instances into channel losses (DDS, domain 193)",
          "[service][ingest][dds]") {
  fdi::dds::Domain domain(193, "fdi-test-unit-ingest");
  fdi::dds::SampleQos q;
  q.deadline_ms = 100;
  // group "imu": units at channels 0, 3, 6, 9; group "gyro": none
  service::Ingest ingest(domain, {"gyro", "imu"}, q, {{}, {0, 3, 6, 9}}, /*filter_groups=*/false);  // counts unknown groups
  auto* writer = domain.make_unit_sample_writer(q);
  auto* channel_writer = domain.make_sample_writer(q);
  for (int i = 0; i < 200; ++i) {
    eprosima::fastdds::dds::PublicationMatchedStatus a, b;
    writer->get_publication_matched_status(a);
    channel_writer->get_publication_matched_status(b);
    if (a.current_count > 0 && b.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Channel 1 of imu sends per channel, first: its instance hashes like unit 1's, and must not
  // be taken for it (nor unit 1's deadline for channel 1's).
  fdi::msg::Sample c;
  c.group_id("imu");
  c.channel_id(1);
  c.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
  c.epoch(0);
  REQUIRE(channel_writer->write(&c));
  std::vector<Event> events, all, lost;  // lost: unit 1 may be overdue already
  for (int i = 0; i < 200 && all.empty(); ++i) ingest.drain(all, std::chrono::milliseconds(10));
  REQUIRE(all.size() == 1);
  CHECK(all[0].channel == 1);
  all.clear();

  fdi::msg::UnitSample s;
  s.group_id("imu");
  s.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
  s.unit_id(1);
  for (int k = 0; k < 3; ++k) {
    s.epoch(static_cast<std::uint64_t>(k));
    s.value({0.5 + k, 1.5 + k, 2.5 + k});
    s.timestamp_ns(1000 + k);
    REQUIRE(writer->write(&s));
  }
  s.unit_id(9);  // not a unit of imu
  REQUIRE(writer->write(&s));
  s.group_id("gyro");  // no units: unknown as well
  s.unit_id(0);
  REQUIRE(writer->write(&s));
  s.group_id("not_ours");
  REQUIRE(writer->write(&s));
  for (int i = 0; i < 200 && (all.size() < 11 || ingest.counters().unknown_group < 1); ++i) {
    ingest.drain(events, std::chrono::milliseconds(10));
    for (const Event& e : events) (e.kind == Event::Kind::lost ? lost : all).push_back(e);
  }
  REQUIRE(all.size() == 11);
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) {
      const Event& e = all[static_cast<std::size_t>(3 * k + a)];
      CHECK(e.kind == Event::Kind::sample);
      CHECK(e.group == 1);
      CHECK(e.channel == 3 + a);
      CHECK(e.epoch == static_cast<std::uint64_t>(k));
      CHECK(e.value == 0.5 + k + a);
      CHECK(e.timestamp_ns == 1000 + k);
    }
  CHECK((all[9].group == 1 && all[9].channel == -1));
  CHECK((all[10].group == 0 && all[10].channel == -1));
  CHECK(ingest.counters().unknown_group == 1);

  // channel 1 goes on
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 1; std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(600); ++k) {
    c.epoch(static_cast<std::uint64_t>(k));
    c.value(0.1);
    channel_writer->write(&c);
    ingest.drain(events, std::chrono::milliseconds(10));
    for (const Event& e : events)
      if (e.kind == Event::Kind::lost) lost.push_back(e);
  }
  // unit 1 has been silent for 600 ms, six deadlines: its three channels are lost, channel 1 never
  std::set<int> lost_channels;
  for (const Event& e : lost) {
    CHECK(e.group == 1);
    CHECK(e.reason == reason::lost_timeout);
    lost_channels.insert(e.channel);
  }
  CHECK(lost_channels == std::set<int>{3, 4, 5});
}
