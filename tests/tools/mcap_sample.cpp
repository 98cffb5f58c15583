// mcap_sample OUT.mcap N [zstd|none]: a test tool (never installed) that writes an MCAP file as
// fdi-monitor --record will: the IDL text of idl/fdi.idl as the "omgidl" schema
// "fdi::msg::Health", channels fdi/health/gyro and fdi/health/accel (CDR), N Health messages
// alternating between them, 10 ms of log time apart, in small chunks (4 KiB) so that several
// form. Prints on stdout, as one JSON object, the fields of the last gyro message it wrote
// (uint64 values beyond 2^53 as strings), for tests/mcap/writer_read_by_official_readers.sh.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "fdi.h"
#include "fdiPubSubTypes.h"
#include "fdi/mcap/mcap_writer.hpp"

namespace {

constexpr std::uint64_t kStartNs = 1'700'000'000'000'000'000ULL;  // a log time in 2023 (ns since the epoch)
constexpr std::uint64_t kStepNs = 10'000'000;                     // 10 ms between messages
constexpr std::size_t kChunkBytes = 4096;                         // small chunks: several in a short file
constexpr std::uint64_t kBeyondDoubles = 9'007'199'254'740'993ULL;  // 2^53 + 1: not a JS number
constexpr int kChannels = 6;                                      // ChannelStatus entries per message

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The i-th message (0-based) of the file: varied values in every kind of field.
fdi::msg::Health make_health(std::uint64_t i, const char* group, std::uint64_t seq, std::uint64_t time_ns) {
  fdi::msg::Health h;
  h.group_id(group);
  h.message_seq(seq);
  h.timestamp_ns(static_cast<std::int64_t>(time_ns));
  h.state(static_cast<fdi::msg::GroupState>((i / 7) % 5));  // 5 GroupState values
  h.quantity(group[0] == 'g' ? fdi::msg::ANGULAR_RATE_DEG_S : fdi::msg::SPECIFIC_FORCE_M_S2);
  h.statistic(0.5 + 0.001 * static_cast<double>(i));
  h.threshold(3.25);
  h.can_detect(i % 3 != 0);
  h.isolated_channel(static_cast<std::int16_t>(i % 4 == 0 ? -1 : static_cast<int>(i % 6)));
  for (std::uint64_t k = 0; k < i % 4; ++k) h.isolated_channels().push_back(static_cast<std::uint16_t>((i + k) % 6));
  h.isolation_delay_s(i % 4 == 0 ? -1.0 : 0.01 * static_cast<double>(i % 9));
  h.detection_epoch(kBeyondDoubles + i);
  h.last_epoch(1000 + i);
  h.strategy("aux_sensor");
  h.strategy_disabled(false);
  h.strategy_error(i % 5 == 0 ? "none yet" : "");
  for (int k = 0; k < kChannels; ++k) {
    fdi::msg::ChannelStatus c;
    c.channel_id(static_cast<std::uint16_t>(k));
    c.state(static_cast<fdi::msg::ChannelState>((i + static_cast<std::uint64_t>(k)) % 4));  // 4 ChannelState values
    c.reason_mask(1u << ((static_cast<std::uint64_t>(k) + i) % 13));                        // 13 reason bits
    c.rejected_samples(i * static_cast<std::uint64_t>(k));
    c.last_epoch(1000 + i - static_cast<std::uint64_t>(k));
    h.channels().push_back(c);
  }
  h.rejected().nan(i);
  h.rejected().undecodable(i / 2);
  h.gdop(1.0 + 0.125 * static_cast<double>(i % 8));
  h.fault().channel_id(static_cast<std::int16_t>(i % 4 == 0 ? -1 : 2));
  h.fault().fault_class(static_cast<fdi::msg::FaultClass>(i % 6));  // 6 FaultClass values
  h.fault().magnitude(0.25 * static_cast<double>(i % 16));
  return h;
}

std::string u64_json(std::uint64_t v) {
  constexpr std::uint64_t kMaxSafeInteger = (1ULL << 53) - 1;  // JS Number.MAX_SAFE_INTEGER
  return v > kMaxSafeInteger ? "\"" + std::to_string(v) + "\"" : std::to_string(v);
}

std::string double_json(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);  // round-trips exactly
  return buf;
}

/// The fields the test compares, as the checker prints them (enums as their numbers).
std::string health_json(const fdi::msg::Health& h) {
  std::ostringstream o;
  o << "{\"group_id\":\"" << h.group_id().to_string() << "\",\"message_seq\":" << u64_json(h.message_seq())
    << ",\"timestamp_ns\":" << u64_json(static_cast<std::uint64_t>(h.timestamp_ns()))
    << ",\"state\":" << static_cast<int>(h.state()) << ",\"statistic\":" << double_json(h.statistic())
    << ",\"can_detect\":" << (h.can_detect() ? "true" : "false") << ",\"isolated_channels\":[";
  for (std::size_t k = 0; k < h.isolated_channels().size(); ++k) o << (k ? "," : "") << h.isolated_channels()[k];
  o << "],\"detection_epoch\":" << u64_json(h.detection_epoch()) << ",\"strategy_error\":\""
    << h.strategy_error().to_string() << "\",\"channels\":[";
  for (std::size_t k = 0; k < h.channels().size(); ++k) {
    const fdi::msg::ChannelStatus& c = h.channels()[k];
    o << (k ? "," : "") << "{\"channel_id\":" << c.channel_id() << ",\"state\":" << static_cast<int>(c.state())
      << ",\"reason_mask\":" << c.reason_mask() << ",\"rejected_samples\":" << u64_json(c.rejected_samples())
      << ",\"last_epoch\":" << u64_json(c.last_epoch()) << "}";
  }
  o << "],\"rejected\":{\"nan\":" << u64_json(h.rejected().nan()) << ",\"undecodable\":"
    << u64_json(h.rejected().undecodable()) << "},\"fault\":{\"channel_id\":" << h.fault().channel_id()
    << ",\"fault_class\":" << static_cast<int>(h.fault().fault_class())
    << ",\"magnitude\":" << double_json(h.fault().magnitude()) << "}}";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: mcap_sample OUT.mcap N [zstd|none]\n";
    return 2;
  }
  try {
    const std::string out = argv[1];
    const std::uint64_t n = std::strtoull(argv[2], nullptr, 10);
    const std::string compression = argc == 4 ? argv[3] : "zstd";

    fdi::mcap::McapWriter::Options options;
    options.compression = compression == "none" ? "" : compression;
    options.chunk_bytes = kChunkBytes;
    options.library = "mcap_sample";
    fdi::mcap::McapWriter writer(out, options);
    const std::uint16_t schema = writer.add_schema("fdi::msg::Health", "omgidl", read_file(FDI_IDL_FILE));
    const char* groups[] = {"gyro", "accel"};
    std::uint16_t channels[2];
    for (int g = 0; g < 2; ++g)
      channels[g] = writer.add_channel(schema, std::string("fdi/health/") + groups[g], "cdr",
                                       {{"dds_topic", "fdi/health"}, {"group_id", groups[g]}});

    fdi::msg::HealthPubSubType type;
    std::string last_gyro = "null";
    for (std::uint64_t i = 0; i < n; ++i) {
      const int g = static_cast<int>(i % 2);
      const std::uint64_t time_ns = kStartNs + i * kStepNs;
      fdi::msg::Health h = make_health(i, groups[g], i / 2 + 1, time_ns);
      // the CDR bytes DDS puts on the wire: encapsulation header (CDR_LE) + body
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&h)());
      if (!type.serialize(&h, &payload)) throw std::runtime_error("Health does not serialize");
      writer.write(channels[g], static_cast<std::uint32_t>(i / 2 + 1), time_ns, time_ns, payload.data, payload.length);
      if (g == 0) last_gyro = health_json(h);
    }
    writer.close();
    std::cout << last_gyro << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mcap_sample: " << e.what() << "\n";
    return 1;
  }
}
