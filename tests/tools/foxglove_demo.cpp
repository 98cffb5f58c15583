// foxglove_demo (a test tool, never installed): the Foxglove WebSocket server
// (monitor/foxglove_server.hpp) fed as fdi-monitor --foxglove will feed it, with real samples of
// the IDL's types: channels fdi/health/gyro (fdi::msg::Health) and fdi/recovered/gyro
// (fdi::msg::Recovered), schema the text of idl/fdi.idl ("omgidl"), messages their CDR
// (encapsulation header first, "cdr"). One group "gyro" of 5 channels: a Health every 100 ms,
// NOMINAL, then ISOLATED with channel 1 after --isolate-after-s; a Recovered at 10 Hz.
//   foxglove_demo [--listen 127.0.0.1:0] [--isolate-after-s 2] [--duration-s 15] [--channel 1]
// The second channel is added 1 s after the start (or at --isolate-after-s when sooner): a client
// connected by then sees it advertised live. SIGUSR1: a burst of kBurst Health messages at once
// on the next tick (a client that reads nothing then has its oldest messages dropped).
// stdout: "url: ws://ADDR:PORT" first, "channel_added_ns: T fdi/recovered/gyro", "isolated_ns: T"
// (wall clock) when it isolates, "burst: N" after a burst, and at the end "published: N" and
// "dropped: N". Exit 0 at the end of --duration-s (or on SIGINT /
// SIGTERM), 1 when the server cannot start, 2 on a usage error.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "fdi.h"
#include "fdiPubSubTypes.h"
#include "foxglove_server.hpp"

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_burst{false};
extern "C" void on_signal(int) { g_stop = true; }
extern "C" void on_burst(int) { g_burst = true; }

constexpr int kChannels = 5;
constexpr double kThreshold = 10.0;
constexpr int kEpochsPerTick = 10;  // 100 Hz epochs, a message every 100 ms
constexpr auto kTick = std::chrono::milliseconds(100);
constexpr int kBurst = 50'000;  // Health messages of a SIGUSR1 burst (~35 MB: beyond the socket buffers)
const char* const kGroup = "gyro";

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Args {
  std::string listen = "127.0.0.1:0";
  double isolate_after_s = 2.0;
  double duration_s = 15.0;
  int channel = 1;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "foxglove_demo: " << why
            << "\nusage: foxglove_demo [--listen IPV4:PORT] [--isolate-after-s S] [--duration-s S] [--channel ID]\n";
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage(k + " needs a value");
    const std::string v = argv[++i];
    try {
      if (k == "--listen") a.listen = v;
      else if (k == "--isolate-after-s") a.isolate_after_s = std::stod(v);
      else if (k == "--duration-s") a.duration_s = std::stod(v);
      else if (k == "--channel") a.channel = std::stoi(v);
      else usage("unknown option " + k);
    } catch (const std::logic_error&) {
      usage("bad value for " + k + ": " + v);
    }
  }
  if (a.channel < 0 || a.channel >= kChannels) usage("--channel is 0.." + std::to_string(kChannels - 1));
  if (a.isolate_after_s < 0 || a.duration_s <= 0) usage("--isolate-after-s >= 0 and --duration-s > 0");
  return a;
}

/// Publishes a sample's CDR as DDS puts it on the wire (encapsulation header + body).
template <class PubSubType, class T>
void publish(fdi::monitor::FoxgloveServer& server, std::uint32_t channel, std::uint64_t log_time_ns, T& m) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) throw std::runtime_error("a sample does not serialize");
  server.publish(channel, log_time_ns, payload.data, payload.length);
}

fdi::msg::Health make_health(std::uint64_t seq, std::uint64_t epoch, std::int64_t now_ns, bool isolated, int channel,
                             std::uint64_t isolation_epoch, double statistic) {
  fdi::msg::Health h;
  h.group_id(kGroup);
  h.message_seq(seq);
  h.timestamp_ns(now_ns);
  h.state(isolated ? fdi::msg::ISOLATED : fdi::msg::NOMINAL);
  h.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
  h.statistic(statistic);
  h.threshold(kThreshold);
  h.can_detect(!isolated);  // 4 mains left: no detection after an isolation
  h.isolated_channel(static_cast<std::int16_t>(isolated ? channel : -1));
  if (isolated) h.isolated_channels().push_back(static_cast<std::uint16_t>(channel));
  h.isolation_delay_s(isolated ? 0.05 : -1.0);
  h.detection_epoch(isolated ? isolation_epoch : 0);
  h.last_epoch(epoch);
  h.strategy("aux_sensor");
  h.strategy_disabled(false);
  for (int k = 0; k < kChannels; ++k) {
    fdi::msg::ChannelStatus c;
    c.channel_id(static_cast<std::uint16_t>(k));
    const bool out = isolated && k == channel;
    c.state(out ? fdi::msg::CHANNEL_ISOLATED : fdi::msg::CHANNEL_OK);
    c.reason_mask(out ? fdi::msg::REASON_ISOLATED : 0u);
    c.last_epoch(epoch);
    h.channels().push_back(c);
  }
  h.gdop(isolated ? 1.9 : 1.5);
  h.fault().channel_id(-1);  // no estimate (aux_sensor makes none)
  return h;
}

fdi::msg::Recovered make_recovered(std::uint64_t epoch, std::int64_t now_ns, bool isolated, int channel, double t) {
  fdi::msg::Recovered r;
  r.group_id(kGroup);
  r.epoch(epoch);
  r.input_epoch(epoch + 2);
  r.source_timestamp_ns(now_ns - 1'000'000);
  r.timestamp_ns(now_ns);
  r.latency_ns(1'000'000);
  r.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
  const std::array<double, 3> estimate{std::sin(t), std::cos(t), 0.1 * t};
  r.estimate(estimate);
  std::uint64_t mask = (1u << kChannels) - 1u;
  if (isolated) mask &= ~(std::uint64_t{1} << channel);
  r.channels_used_mask(mask);
  r.gdop(isolated ? 1.9 : 1.5);
  r.state(isolated ? fdi::msg::ISOLATED : fdi::msg::NOMINAL);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGUSR1, on_burst);
  try {
    const std::string idl = read_file(FDI_IDL_FILE);
    fdi::monitor::FoxgloveServer server(args.listen, "foxglove_demo");
    const std::uint32_t health_ch = server.add_channel("fdi/health/gyro", "cdr", "fdi::msg::Health", idl, "omgidl");
    std::cout << "url: " << server.url() << std::endl;
    std::uint32_t recovered_ch = 0;

    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    std::uint64_t seq = 0, epoch = 0, isolation_epoch = 0, published = 0;
    bool isolated = false;
    while (!g_stop) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (t >= args.duration_s) break;
      if (!isolated && t >= args.isolate_after_s) {
        isolated = true;
        isolation_epoch = epoch;
        std::cout << "isolated_ns: " << wall_ns() << std::endl;
      }
            if (recovered_ch == 0 && t >= std::min(1.0, args.isolate_after_s)) {
        recovered_ch = server.add_channel("fdi/recovered/gyro", "cdr", "fdi::msg::Recovered", idl, "omgidl");
        std::cout << "channel_added_ns: " << wall_ns() << " fdi/recovered/gyro" << std::endl;
      }
      const std::int64_t now = wall_ns();
      epoch += kEpochsPerTick;
      const double statistic = isolated ? 0.8 : 1.0 + 0.5 * std::sin(t);
      fdi::msg::Health h = make_health(++seq, epoch, now, isolated, args.channel, isolation_epoch, statistic);
      publish<fdi::msg::HealthPubSubType>(server, health_ch, static_cast<std::uint64_t>(now), h);
      ++published;
      if (g_burst.exchange(false)) {
        for (int i = 0; i < kBurst; ++i, ++published) {
          fdi::msg::Health b = make_health(++seq, epoch, now, isolated, args.channel, isolation_epoch, statistic);
          publish<fdi::msg::HealthPubSubType>(server, health_ch, static_cast<std::uint64_t>(now), b);
        }
        std::cout << "burst: " << kBurst << std::endl;
      }
      if (recovered_ch != 0) {
        fdi::msg::Recovered r = make_recovered(epoch, now, isolated, args.channel, t);
        publish<fdi::msg::RecoveredPubSubType>(server, recovered_ch, static_cast<std::uint64_t>(now), r);
        ++published;
      }
      next += kTick;
      std::this_thread::sleep_until(next);
    }
    std::cout << "published: " << published << "\ndropped: " << server.dropped_messages() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "foxglove_demo: " << e.what() << "\n";
    return 1;
  }
}
