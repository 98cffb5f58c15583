// Conflicting sources: two writers of one channel delivering different values for
// the same epoch are counted `conflicting`, flag the channel (reason::conflicting_sources,
// SUSPECT) for a hold after the last one, and are logged by the engine; the estimate keeps the
// first value. Pure: the core's SourceLedger and GroupMonitor, then the engine without DDS.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "fdi/service/engine.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/runtime/group_monitor.hpp"
#include "fdi/runtime/source_ledger.hpp"
#include "fdi/service/service_config.hpp"
#include "fdi/simulation/sensor_model.hpp"

using namespace fdi;

namespace {

constexpr std::int64_t ms = 1'000'000;
constexpr std::uint64_t kGenuine = 0x1111, kOther = 0x2222;
const Eigen::Vector3d kTruth(0.5, -0.25, 1.0);  // deg/s

GroupModel four_main() { return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/four_main.yaml"); }

AlignerConfig aligner() {
  AlignerConfig a;
  a.buffer_epochs = 16;
  a.timeout_ns = 50 * ms;
  a.stale_ns = 200 * ms;
  a.conflict_hold_ns = 1000 * ms;
  return a;
}

/// A 4-main group fed at 100 Hz by a genuine source; a second source can be mixed in.
struct Feed {
  Feed() : model(four_main()), mon("gyro", model, nullptr, aligner()), sensors(model.h, model.sensors, 0.01, 7) {}
  /// The genuine samples of epoch k (all four channels) at time t.
  std::vector<SampleVerdict> genuine(long k) {
    double v[4];
    sensors.sample(k, kTruth, v);
    std::vector<SampleVerdict> got;
    for (int c = 0; c < 4; ++c) got.push_back(mon.on_sample(c, static_cast<std::uint64_t>(k), v[c], t, t, kGenuine));
    last.assign(v, v + 4);
    return got;
  }
  void process() {
    mon.process(t, out);
    t += 10 * ms;
  }
  const ChannelHealth& channel(int c) { return mon.health(t).channels[static_cast<std::size_t>(c)]; }

  GroupModel model;
  GroupMonitor mon;
  SensorArray sensors;
  std::vector<RecoveredEstimate> out;
  std::vector<double> last;
  std::int64_t t = 1000 * ms;
};

}  // namespace

TEST_CASE("SourceLedger: another known source with another value for a remembered epoch conflicts", "[conflicts]") {
  SourceLedger l(2, 4);
  double first = 0.0;
  l.record(0, 10, 0.5, kGenuine);
  CHECK(l.conflicts(0, 10, 0.75, kOther, first));
  CHECK(first == 0.5);
  CHECK_FALSE(l.conflicts(0, 10, 0.75, kGenuine, first));  // the same writer again: a duplicate
  CHECK_FALSE(l.conflicts(0, 10, 0.5, kOther, first));     // the same value: a duplicate
  CHECK_FALSE(l.conflicts(0, 10, 0.75, 0, first));         // unknown source: cannot tell
  CHECK_FALSE(l.conflicts(1, 10, 0.75, kOther, first));    // another channel: nothing recorded
  CHECK_FALSE(l.conflicts(0, 11, 0.75, kOther, first));    // another epoch
  CHECK(l.conflicts(0, 10, -0.5, kOther, first));          // bit for bit
  l.record(0, 14, 1.0, kGenuine);                          // 14 % 4 == 10 % 4: epoch 10 forgotten
  CHECK_FALSE(l.conflicts(0, 10, 0.75, kOther, first));
  CHECK(l.conflicts(0, 14, 0.75, kOther, first));
  l.record(1, 3, 0.5, 0);  // recorded from an unknown source: never compared
  CHECK_FALSE(l.conflicts(1, 3, 0.75, kOther, first));
  CHECK_FALSE(l.conflicts(-1, 3, 0.75, kOther, first));
  CHECK_FALSE(l.conflicts(2, 3, 0.75, kOther, first));
}

TEST_CASE("GroupMonitor: a second writer with other values is conflicting, flags the channel for the hold, "
          "and leaves the estimate alone",
          "[conflicts]") {
  GIVEN("a group fed by one writer, and a twin fed the same samples only") {
    Feed f, twin;
    for (long k = 0; k < 100; ++k) {
      for (auto v : f.genuine(k)) REQUIRE(v == SampleVerdict::accepted);
      twin.genuine(k);
      f.process();
      twin.process();
    }
    REQUIRE(f.channel(0).state == ChannelState::ok);
    REQUIRE(f.mon.last_conflict().channel == -1);
    WHEN("a second writer sends other values for channel 1, for epochs still buffered and already processed") {
      long k = 100;
      for (; k < 150; ++k) {
        f.genuine(k);
        twin.genuine(k);
        // still buffered: the second comes right after the genuine one
        CHECK(f.mon.on_sample(1, static_cast<std::uint64_t>(k), f.last[1] + 1.0, f.t, f.t, kOther) == SampleVerdict::conflicting);
        f.process();
        twin.process();
        // already processed: a late one for the epoch before
        CHECK(f.mon.on_sample(1, static_cast<std::uint64_t>(k - 1), 0.0, f.t, f.t, kOther) == SampleVerdict::conflicting);
      }
      THEN("they are counted conflicting, not duplicate or out_of_order, and channel 1 is SUSPECT with the bit") {
        const GroupHealth& h = f.mon.health(f.t);
        CHECK(h.rejected.conflicting == 100);
        CHECK(h.rejected.duplicate == 0);
        CHECK(h.rejected.out_of_order == 0);
        CHECK(h.rejected.total() == 100);
        CHECK(h.channels[1].state == ChannelState::suspect);
        CHECK((h.channels[1].reasons & reason::conflicting_sources) != 0);
        CHECK((h.channels[0].reasons & reason::conflicting_sources) == 0);
        CHECK(h.channels[0].state == ChannelState::ok);
        CHECK(f.mon.last_conflict().channel == 1);
        CHECK(f.mon.last_conflict().epoch == 148);
        CHECK(f.mon.last_conflict().other_value == 0.0);
        AND_THEN("the estimate is the twin's, bit for bit: the first value stays") {
          REQUIRE(f.out.size() == twin.out.size());
          for (std::size_t i = 0; i < f.out.size(); ++i) CHECK(f.out[i].estimate == twin.out[i].estimate);
        }
      }
      AND_WHEN("the second writer stops") {
        int suspect_epochs = 0;
        for (; k < 400; ++k) {
          f.genuine(k);
          f.process();
          if (f.channel(1).state == ChannelState::suspect) ++suspect_epochs;
        }
        THEN("the bit holds 1 s (100 epochs at 100 Hz), then clears and the channel is OK") {
          CHECK(suspect_epochs >= 99);
          CHECK(suspect_epochs <= 101);
          CHECK((f.channel(1).reasons & reason::conflicting_sources) == 0);
          CHECK(f.channel(1).state == ChannelState::ok);
          CHECK(f.mon.health(f.t).rejected.conflicting == 100);
        }
      }
    }
  }
}

TEST_CASE("GroupMonitor: a forger two epochs ahead is noticed when the genuine samples arrive late", "[conflicts]") {
  Feed f;
  for (long k = 0; k < 100; ++k) {
    f.genuine(k);
    f.process();
  }
  // the forger mirrors channel 0 two epochs ahead, +1 deg/s: its sample of k + 2 comes first
  int conflicting = 0;
  for (long k = 100; k < 130; ++k) {
    const double forged = 1.0 + 0.001 * static_cast<double>(k);  // deg/s; any value but the genuine one
    REQUIRE(f.mon.on_sample(0, static_cast<std::uint64_t>(k + 2), forged, f.t, f.t, kOther) == SampleVerdict::accepted);
    const auto got = f.genuine(k);
    if (k >= 102) {  // from here the genuine channel-0 sample comes second
      CHECK((got[0] == SampleVerdict::conflicting));
      conflicting += got[0] == SampleVerdict::conflicting;
    }
    f.process();
  }
  // also once the forged epochs were processed (out_of_order to the aligner): 130 and 131
  // close on the alignment timeout with channel 0 only
  f.t += 60 * ms;
  f.process();
  const auto late = f.genuine(130);
  CHECK((late[0] == SampleVerdict::conflicting));
  CHECK(f.mon.health(f.t).rejected.conflicting == static_cast<std::uint64_t>(conflicting + 1));
  CHECK((f.channel(0).reasons & reason::conflicting_sources) != 0);
}

TEST_CASE("GroupMonitor: the same value from another writer, or any repeat from an unknown one, stays a duplicate", "[conflicts]") {
  Feed f;
  for (long k = 0; k < 20; ++k) {
    f.genuine(k);
    CHECK(f.mon.on_sample(2, static_cast<std::uint64_t>(k), f.last[2], f.t, f.t, kOther) == SampleVerdict::duplicate);
    CHECK(f.mon.on_sample(3, static_cast<std::uint64_t>(k), f.last[3] + 1.0, f.t, f.t, kGenuine) == SampleVerdict::duplicate);
    CHECK(f.mon.on_sample(0, static_cast<std::uint64_t>(k), f.last[0] + 1.0, f.t, f.t) == SampleVerdict::duplicate);  // source 0
    f.process();
  }
  const GroupHealth& h = f.mon.health(f.t);
  CHECK(h.rejected.conflicting == 0);
  CHECK(h.rejected.duplicate == 60);
  for (const auto& ch : h.channels) CHECK((ch.reasons & reason::conflicting_sources) == 0);
}

namespace {

config::ServiceConfig service_config() {
  config::ServiceConfig cfg;
  cfg.heartbeat_ms = 1000;
  cfg.deadline_ms = 200;
  cfg.alignment = aligner();
  config::ServiceGroup g;
  g.id = "gyro";
  g.group = four_main();
  cfg.groups.push_back(g);
  return cfg;
}

std::size_t count_logs(const std::vector<service::LogLine>& logs, service::LogLevel level, const std::string& part) {
  std::size_t n = 0;
  for (const auto& l : logs)
    if (l.level == level && l.text.find(part) != std::string::npos) ++n;
  return n;
}

}  // namespace

TEST_CASE("Engine: one warn line per second at most while conflicts come, one info line when they clear", "[conflicts]") {
  const config::ServiceConfig cfg = service_config();
  service::Engine engine(cfg);
  SensorArray sensors(cfg.groups[0].group.h, cfg.groups[0].group.sensors, 0.01, 3);
  service::IngestCounters counters;
  service::EngineOutput out;
  std::vector<service::LogLine> logs;
  std::int64_t t = 1000 * ms;
  auto epoch = [&](long k, bool second_writer) {
    double v[4];
    sensors.sample(k, kTruth, v);
    for (int c = 0; c < 4; ++c) {
      service::Event e;
      e.group = 0;
      e.channel = c;
      e.epoch = static_cast<std::uint64_t>(k);
      e.value = v[c];
      e.timestamp_ns = t;
      e.arrival_ns = t;
      e.source = kGenuine;
      engine.consume(e);
      if (second_writer && c == 0) {
        e.value = 0.25;
        e.source = kOther;
        engine.consume(e);
      }
    }
    out.clear();
    engine.step(t, counters, out);
    logs.insert(logs.end(), out.logs.begin(), out.logs.end());
    t += 10 * ms;
  };
  long k = 0;
  for (; k < 100; ++k) epoch(k, false);
  CHECK(count_logs(logs, service::LogLevel::warn, "conflicting sources") == 0);
  for (; k < 350; ++k) epoch(k, true);  // 2.5 s of conflicts
  const std::size_t warns = count_logs(logs, service::LogLevel::warn,
                                       "group gyro: channel_id 0 receives different values for the same epoch from two writers (epoch ");
  CHECK(warns == 3);  // at 0, 1 and 2 s
  CHECK(count_logs(logs, service::LogLevel::warn, " vs 0.25 deg/s): conflicting sources; ") == warns);
  CHECK(count_logs(logs, service::LogLevel::warn, "conflicting sources; 1 so far") == 1);
  CHECK(count_logs(logs, service::LogLevel::info, "conflicting sources cleared") == 0);
  CHECK(engine.monitor(0).last_health().rejected.conflicting == 250);
  const std::size_t before = logs.size();
  for (; k < 480; ++k) epoch(k, false);  // 1.3 s quiet: cleared after the 1 s hold
  const std::vector<service::LogLine> after(logs.begin() + static_cast<std::ptrdiff_t>(before), logs.end());
  CHECK(count_logs(after, service::LogLevel::info, "group gyro: conflicting sources cleared (none for 1 s; 250 conflicting sample(s) since start)") == 1);
  // the conflicts since the last warn line (2 s) are said once more, a second later
  CHECK(count_logs(after, service::LogLevel::warn, "conflicting sources") == 1);
  CHECK(count_logs(after, service::LogLevel::warn, "conflicting sources; 250 so far") == 1);
  CHECK(count_logs(logs, service::LogLevel::warn, "conflicting 250)") >= 1);  // in the rejected-samples totals line
}
