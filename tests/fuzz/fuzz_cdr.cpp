// Fuzz target `cdr`: the CDR decoding of every topic of idl/fdi.idl. The first byte picks the
// type (Sample, UnitSample, Health, Recovered, Calibration, Command, CommandReply), the rest is
// the serialized payload (encapsulation header included) handed to deserialize() of the type
// support the tools register (the generated PubSubType in domain.cpp's Guarded), as Fast DDS
// does for a received sample. Then, where the project decodes the
// message itself, that decoding runs: a Sample or UnitSample becomes the ingest's Events
// (append_unit_events for a unit sample) for a service Engine (configs/service.yaml's gyro
// group and a 4-unit imu group), a Command goes through decode_command and Engine::execute; the
// engine's outputs are converted (convert.cpp) and serialized. Invariants: a decoded message
// re-serializes to bytes that decode and re-serialize to the same bytes; nothing crashes.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fdi/dds/convert.hpp"
#include "fdi/service/engine.hpp"
#include "fdi.h"
#include "fdiPubSubTypes.h"
#include "fdi/plugin_host.hpp"
#include "fdi/service/service_config.hpp"
#include "fuzz_common.hpp"
#include "fdi/dds/guarded_type.hpp"
#include "ingest_queue.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using fdi::fuzz::Bytes;

constexpr std::uint32_t kMaxPayload = 1 << 16;

const fdi::config::ServiceConfig& service_config() {
  // The engines made per input load the plugins and, when they go, unload them: held here, the
  // plugins stay loaded (libFuzzer keeps pointers to an instrumented module's counters). Every
  // plugin the build has, not only the config's: a SWITCH_STRATEGY command naming another group
  // file (groups/parity_glr.yaml) loads its plugin too, and its unloading made libFuzzer read
  // unmapped counters (a SEGV in TracePC::CollectFeatures, CI, seed 1917038612).
  static const std::vector<std::shared_ptr<fdi::LoadedPlugin>> held = [] {
    std::vector<std::shared_ptr<fdi::LoadedPlugin>> all;
    for (const char* name : {"aux_sensor", "imu_array", "parity_glr", "knn_cluster", "five_principal"}) {
      try {
        all.push_back(fdi::load_plugin(name));
      } catch (const std::exception&) {
        // not built in this configuration: no command can load it either
      }
    }
    return all;
  }();
  (void)held;
  static const fdi::config::ServiceConfig cfg = [] {
    const std::string yaml =
        "service:\n"
        "  name: fuzz\n"
        "  allow_unsecured_commands: true\n"
        "  groups:\n"
        "    - {id: gyro, quantity: angular_rate, config: groups/aux_sensor.yaml}\n"
        "    - {id: imu, quantity: angular_rate, config: groups/quadrotor_mimu.yaml}\n";
    return fdi::config::parse_service(yaml, "fuzz-service.yaml", fdi::fuzz::source_path("configs"));
  }();
  return cfg;
}

/// Serializes `m` with its type support into a payload (false: it does not fit).
template <typename T>
bool serialize(eprosima::fastdds::dds::TopicDataType& type, T& m, SerializedPayload_t& out) {
  const std::uint32_t size = type.getSerializedSizeProvider(&m)();
  out.reserve(size + 8);
  return type.serialize(&m, &out);
}

/// Decodes with the type support the tools register (domain.cpp: the generated one, Guarded).
template <typename T, typename Type>
bool decode_and_round_trip(const std::string& bytes, T& m) {
  fdi::dds::Guarded<Type> type;
  SerializedPayload_t in(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(in.data, bytes.data(), bytes.size());
  in.length = static_cast<std::uint32_t>(bytes.size());
  if (!type.deserialize(&in, &m)) return false;
  SerializedPayload_t once, twice;
  FDI_FUZZ_CHECK(serialize(type, m, once), "a decoded message serializes");
  T again;
  FDI_FUZZ_CHECK(type.deserialize(&once, &again), "a re-serialized message decodes");
  FDI_FUZZ_CHECK(serialize(type, again, twice), "and serializes again");
  FDI_FUZZ_CHECK(once.length == twice.length && std::memcmp(once.data, twice.data, once.length) == 0,
                 "serialize(deserialize(serialize(m))) == serialize(m)");
  return true;
}

/// The engine's outputs as the publisher sends them (convert.cpp), serialized.
void publish(const fdi::service::EngineOutput& out) {
  const auto& cfg = service_config();
  for (const auto& h : out.health) {
    const auto& g = cfg.groups[h.group];
    fdi::msg::Health m;
    fdi::dds::fill_health(m, g.id, g.quantity, h.health, {h.unknown_group, h.queue_overrun, h.undecodable}, h.seq);
    fdi::msg::HealthPubSubType type;
    SerializedPayload_t p;
    FDI_FUZZ_CHECK(serialize(type, m, p), "a filled Health serializes");
  }
  for (const auto& r : out.recovered) {
    const auto& g = cfg.groups[r.group];
    fdi::msg::Recovered m;
    fdi::dds::fill_recovered(m, g.id, g.quantity, r.estimate);
    fdi::msg::RecoveredPubSubType type;
    SerializedPayload_t p;
    FDI_FUZZ_CHECK(serialize(type, m, p), "a filled Recovered serializes");
  }
  for (const auto& c : out.calibration) {
    fdi::msg::Calibration m;
    fdi::dds::fill_calibration(m, cfg.groups[c.group].id, c.report);
    fdi::msg::CalibrationPubSubType type;
    SerializedPayload_t p;
    FDI_FUZZ_CHECK(serialize(type, m, p), "a filled Calibration serializes");
  }
}

/// The ingest's view of a sample message: the group's index by id, as Ingest does.
void ingest(fdi::service::Engine& engine, std::vector<fdi::service::Event>& events) {
  fdi::service::EngineOutput out;
  std::int64_t now = 1'000'000'000;
  for (const auto& e : events) engine.consume(e);
  for (int i = 0; i < 3; ++i, now += 60'000'000) {
    engine.step(now, fdi::service::IngestCounters{}, out);
    publish(out);
    out.clear();
  }
}

/// Paths a SWITCH_STRATEGY argument may not name here (device and kernel files can block).
bool names_special_files(const std::string& s) {
  for (const char* p : {"dev", "proc", "sys", "run"})
    if (s.find(p) != std::string::npos) return true;
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxPayload) return 0;
  Bytes in(data, size);
  const std::uint8_t which = in.byte();
  const std::string payload = in.rest();
  const auto& cfg = service_config();
  switch (which % 7) {
    case 0: {
      fdi::msg::Sample s;
      if (!decode_and_round_trip<fdi::msg::Sample, fdi::msg::SamplePubSubType>(payload, s)) break;
      fdi::service::Engine engine(cfg);
      const int gi = engine.group_index(s.group_id().to_string());
      if (gi < 0) break;  // the ingest counts it as unknown_group
      fdi::service::Event e;
      e.group = gi;
      e.channel = s.channel_id();
      e.epoch = s.epoch();
      e.value = s.value();
      e.timestamp_ns = s.timestamp_ns();
      e.arrival_ns = 1'000'000'000;
      std::vector<fdi::service::Event> events{e};
      ingest(engine, events);
      break;
    }
    case 1: {
      fdi::msg::UnitSample s;
      if (!decode_and_round_trip<fdi::msg::UnitSample, fdi::msg::UnitSamplePubSubType>(payload, s)) break;
      fdi::service::Engine engine(cfg);
      const int gi = engine.group_index(s.group_id().to_string());
      if (gi < 0) break;
      const fdi::UnitLayout layout = fdi::unit_layout_of(cfg.groups[static_cast<std::size_t>(gi)].group);
      std::vector<fdi::service::Event> events;
      fdi::service::append_unit_events(gi, layout, s.unit_id(), s.epoch(), s.value(), s.timestamp_ns(), 1'000'000'000, events);
      FDI_FUZZ_CHECK(events.size() == 1 || events.size() == 3, "a unit sample is one unknown or three axes");
      ingest(engine, events);
      break;
    }
    case 2: {
      fdi::msg::Health m;
      decode_and_round_trip<fdi::msg::Health, fdi::msg::HealthPubSubType>(payload, m);
      break;
    }
    case 3: {
      fdi::msg::Recovered m;
      decode_and_round_trip<fdi::msg::Recovered, fdi::msg::RecoveredPubSubType>(payload, m);
      break;
    }
    case 4: {
      fdi::msg::Calibration m;
      decode_and_round_trip<fdi::msg::Calibration, fdi::msg::CalibrationPubSubType>(payload, m);
      break;
    }
    case 5: {
      fdi::msg::Command c;
      if (!decode_and_round_trip<fdi::msg::Command, fdi::msg::CommandPubSubType>(payload, c)) break;
      if (names_special_files(c.argument().to_string())) break;
      fdi::service::CommandRequest req;
      const fdi::service::CommandOutcome o = fdi::service::decode_command(c, (which & 8) != 0, cfg, req);
      if (!o.accepted) {
        FDI_FUZZ_CHECK(!o.reason.empty(), "a refusal says why");
        break;
      }
      fdi::service::Engine engine(cfg);
      fdi::service::EngineOutput out;
      engine.execute(req, out);
      break;
    }
    default: {
      fdi::msg::CommandReply m;
      decode_and_round_trip<fdi::msg::CommandReply, fdi::msg::CommandReplyPubSubType>(payload, m);
      break;
    }
  }
  return 0;
}
