// The service's engine without DDS: events in, recovered estimates, health publications and
// log lines out, with the clock passed in.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <utility>

#include "fdi/service/engine.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/service/service_config.hpp"
#include "fdi/simulation/sensor_model.hpp"

using namespace fdi;
using fdi::service::Engine;
using fdi::service::EngineOutput;
using fdi::service::Event;
using fdi::service::IngestCounters;
using fdi::service::LogLevel;

namespace {

constexpr std::int64_t ms = 1'000'000;
const Eigen::Vector3d kTruth(0.5, -0.25, 1.0);  // deg/s

config::ServiceConfig service_config() {
  config::ServiceConfig cfg;
  cfg.heartbeat_ms = 1000;
  cfg.deadline_ms = 200;
  cfg.alignment.buffer_epochs = 16;
  cfg.alignment.timeout_ns = 50 * ms;
  cfg.alignment.stale_ns = 200 * ms;
  config::ServiceGroup g;
  g.id = "gyro";
  g.group = config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/four_main.yaml");
  cfg.groups.push_back(g);
  return cfg;
}

/// An engine fed by a simulated 4-main source at 100 Hz, stepped once per epoch.
struct Fixture {
  Fixture() : cfg(service_config()), engine(cfg), sensors(cfg.groups[0].group.h, cfg.groups[0].group.sensors, 0.01, 21) {}

  /// One epoch of every channel except `skip` (and `nan_channel` sent as NaN), then a step.
  void epoch(int skip = -1, int nan_channel = -1) {
    double v[4];
    sensors.sample(k, kTruth, v);
    for (int c = 0; c < 4; ++c) {
      if (c == skip) continue;
      Event e;
      e.group = 0;
      e.channel = c;
      e.epoch = static_cast<std::uint64_t>(k);
      e.value = c == nan_channel ? std::nan("") : v[c];
      e.timestamp_ns = t;
      e.arrival_ns = t;
      engine.consume(e);
    }
    step();
    ++k;
  }
  void step() {
    out.clear();
    engine.step(t, counters, out);
    t += 10 * ms;
  }
  std::size_t count_logs(LogLevel level, const std::string& part) const {
    std::size_t n = 0;
    for (const auto& l : out.logs)
      if (l.level == level && l.text.find(part) != std::string::npos) ++n;
    return n;
  }

  config::ServiceConfig cfg;
  Engine engine;
  SensorArray sensors;
  IngestCounters counters;
  EngineOutput out;
  std::int64_t t = 5000 * ms;
  long k = 0;
};

}  // namespace

SCENARIO("the engine publishes health at once on a change and otherwise at the heartbeat", "[service]") {
  GIVEN("an engine running a healthy group") {
    Fixture f;
    f.epoch();
    REQUIRE(f.out.health.size() == 1);  // the first health goes out at once
    CHECK(f.out.health[0].seq == 1);
    CHECK(f.count_logs(LogLevel::info, "group gyro: STALE (waiting for samples)") == 1);
    for (int i = 0; i < 200; ++i) f.epoch();
    REQUIRE(f.engine.monitor(0).last_health().state == GroupState::nominal);
    WHEN("epochs go on with no change") {
      std::vector<std::int64_t> published_at;
      std::uint64_t last_seq = 0;
      std::size_t recovered = 0;
      for (int i = 0; i < 300; ++i) {
        const std::int64_t now = f.t;
        f.epoch();
        recovered += f.out.recovered.size();
        for (const auto& h : f.out.health) {
          if (last_seq > 0) CHECK(h.seq == last_seq + 1);  // one by one
          last_seq = h.seq;
          if (h.health.state == GroupState::nominal) published_at.push_back(now);
        }
      }
      THEN("a recovered estimate goes out every epoch and health once per heartbeat_ms") {
        CHECK(recovered >= 295);
        REQUIRE(published_at.size() >= 3);
        for (std::size_t i = 1; i < published_at.size(); ++i) CHECK(published_at[i] - published_at[i - 1] == 1000 * ms);
      }
    }
    WHEN("a channel is lost") {
      f.epoch();
      Event lost;
      lost.kind = Event::Kind::lost;
      lost.group = 0;
      lost.channel = 2;
      lost.reason = reason::writer_gone;
      lost.arrival_ns = f.t;
      f.engine.consume(lost);
      f.step();
      THEN("its health is published in the same step, with the reason and a log line") {
        REQUIRE(f.out.health.size() == 1);
        CHECK(f.out.health[0].health.channels[2].state == ChannelState::stale);
        CHECK(f.out.health[0].health.channels[2].reasons == reason::writer_gone);
        CHECK(f.count_logs(LogLevel::info, "channel_id 2 OK -> STALE") == 1);
      }
    }
  }
}

SCENARIO("rejected samples are warned about at most once per second", "[service]") {
  GIVEN("an engine running a group whose channel 1 sends NaN every epoch") {
    Fixture f;
    WHEN("two and a half seconds go by") {
      std::vector<std::int64_t> warned_at;
      for (int i = 0; i < 250; ++i) {
        const std::int64_t now = f.t;
        f.epoch(-1, 1);
        if (f.count_logs(LogLevel::warn, "sample(s) rejected in the last second") > 0) warned_at.push_back(now);
      }
      THEN("the first warning comes at once, then one per second, each with the totals") {
        REQUIRE(warned_at.size() == 3);
        CHECK(warned_at[1] - warned_at[0] == 1000 * ms);
        CHECK(warned_at[2] - warned_at[1] == 1000 * ms);
        CHECK(f.engine.monitor(0).last_health().rejected.nan == 250);
      }
    }
  }
}

SCENARIO("the ingest's counters become log lines and health fields", "[service]") {
  GIVEN("a running engine") {
    Fixture f;
    for (int i = 0; i < 200; ++i) f.epoch();
    REQUIRE(f.engine.monitor(0).last_health().state == GroupState::nominal);
    WHEN("the ingest reports samples of an unknown group and a queue overrun") {
      f.counters.unknown_group = 7;
      f.counters.last_unknown_group = "nope";
      f.counters.overrun = 3;
      f.epoch();
      THEN("one warning and one error say so at once, and the next health carries them") {
        CHECK(f.count_logs(LogLevel::warn, "7 sample(s) for group ids this service does not run (last: 'nope')") == 1);
        CHECK(f.count_logs(LogLevel::error, "fell 3 sample(s) behind") == 1);
        f.counters.unknown_group = 9;
        f.epoch();  // unknown: rate-limited; overrun: unchanged
        CHECK(f.out.logs.empty());
        for (int i = 0; i < 100; ++i) f.epoch();
        bool seen_health = false;
        for (int i = 0; i < 100 && !seen_health; ++i) {
          f.epoch();
          for (const auto& h : f.out.health) {
            CHECK(h.unknown_group == 9);
            CHECK(h.queue_overrun == 3);
            seen_health = true;
          }
        }
        CHECK(seen_health);
      }
    }
  }
}

TEST_CASE("events for a group or channel the engine does not run are ignored", "[service]") {
  Fixture f;
  Event e;
  e.group = 5;
  f.engine.consume(e);
  e.group = -1;
  f.engine.consume(e);
  e.group = 0;
  e.kind = Event::Kind::lost;
  e.channel = 99;
  f.engine.consume(e);
  f.step();
  CHECK(f.engine.group_index("gyro") == 0);
  CHECK(f.engine.group_index("accel") == -1);
}

SCENARIO("a calibrating strategy's report goes out on each change of its state and once per second", "[service][calibration]") {
  GIVEN("an engine running the quadrotor's four units with imu_array, fed simulated units at 120 Hz") {
    config::ServiceConfig cfg = service_config();
    cfg.groups[0].id = "imu";
    cfg.groups[0].group = config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/quadrotor_mimu.yaml");
    const GroupModel& model = cfg.groups[0].group;
    Engine engine(cfg);
    SensorArray sensors(model.h, model.sensors, model.dt_s(), 31);
    EngineOutput out;
    IngestCounters counters;
    const std::int64_t dt_ns = 1'000'000'000 / 120;
    std::int64_t t = 5000 * ms;
    std::vector<std::pair<std::int64_t, CalibrationState>> published;
    std::vector<std::string> logs;
    std::vector<double> v(12);
    WHEN("ten seconds of healthy samples go by, one engine step per epoch") {
      for (long k = 0; k < 1200; ++k) {
        const double ts = static_cast<double>(k) / 120.0;
        sensors.sample(k, Eigen::Vector3d(10.0 * std::sin(ts), 5.0 * std::cos(2.0 * ts), 2.0), v.data());
        for (int c = 0; c < 12; ++c) {
          Event e;
          e.group = 0;
          e.channel = c;
          e.epoch = static_cast<std::uint64_t>(k);
          e.value = v[static_cast<std::size_t>(c)];
          e.timestamp_ns = t;
          e.arrival_ns = t;
          engine.consume(e);
        }
        out.clear();
        engine.step(t, counters, out);
        for (const auto& c : out.calibration) {
          CHECK(c.group == 0);
          CHECK_FALSE(c.report.entries.empty());
          published.emplace_back(t, c.report.state);
        }
        for (const auto& l : out.logs)
          if (l.text.find("calibrat") != std::string::npos) logs.push_back(l.text);
        t += dt_ns;
      }
      THEN("calibrating at once, tracking in the step it completes, and otherwise one report per second") {
        REQUIRE(published.size() >= 10);
        CHECK(published.front().first == 5000 * ms);
        CHECK(published.front().second == CalibrationState::calibrating);
        std::size_t changes = 0;
        for (std::size_t i = 1; i < published.size(); ++i) {
          if (published[i].second != published[i - 1].second) {
            ++changes;
            continue;
          }
          CHECK(published[i].first - published[i - 1].first >= 1000 * ms);
          CHECK(published[i].first - published[i - 1].first < 1000 * ms + dt_ns + 1);
        }
        CHECK(published.back().second == CalibrationState::tracking);
        CHECK(changes >= 1);
        REQUIRE(logs.size() >= 2 + 5);
        CHECK(logs[0] == "group imu: calibration none -> calibrating (epoch 0)");
        CHECK(logs[1].rfind("group imu: calibration calibrating -> tracking (epoch ", 0) == 0);
        std::size_t unit_lines = 0;
        for (const auto& l : logs)
          if (l.find("group imu: calibrated unit imu") == 0 && l.find("y (channel_id ") != std::string::npos &&
              l.find(" ± ") != std::string::npos)
            ++unit_lines;
        CHECK(unit_lines == 4);
      }
    }
  }
}
