// web_demo (a test tool, never installed): the dashboard's server (monitor/web_server.hpp) fed
// by a scripted fake monitor, as fdi-monitor --web feeds it: one group "gyro" (5 channels,
// aux_sensor, owner fdi-service) NOMINAL, FAULT_DETECTED for 0.1 s before --isolate-after-s,
// then ISOLATED with channel 1 (sensor 2). Health every 100 ms, recovered at 10 Hz,
// calibration once per second, a monitor heartbeat every second; /api/status and the
// snapshot agree with what was broadcast.
//   web_demo [--listen 127.0.0.1:0] [--isolate-after-s 2] [--duration-s 20] [--channel 1]
//            [--from-first-client]
// --from-first-client: --isolate-after-s counts from the first WebSocket client (a browser that
// takes long to start still sees the isolation happen live), not from the start.
// stdout: "url: http://ADDR:PORT/" first, "isolated_ns: T" (wall clock) when it isolates.
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "web_server.hpp"

namespace {

using json = nlohmann::ordered_json;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr int kChannels = 5;
constexpr double kThreshold = 10.0;
constexpr int kEpochsPerTick = 10;  // 100 Hz epochs, a health every 100 ms
const char* const kGroup = "gyro";
const char* const kOwner = "fdi-service";

// What the fake monitor has told the clients so far (guarded by mu): /api/status says the same.
struct Feed {
  std::mutex mu;
  json health = nullptr;
  json recovered = nullptr;
  json calibration = nullptr;
  std::deque<json> history;  // last 60 s
  std::vector<json> log;
  std::int64_t now_ns = 0;

  std::string status(const char* type) {
    std::lock_guard<std::mutex> lock(mu);
    json g;
    g["group_id"] = kGroup;
    g["stale"] = false;
    g["owner"] = kOwner;
    g["health"] = health;
    g["recovered"] = recovered;
    g["calibration"] = calibration;
    g["history"] = json::array();
    for (const auto& h : history) g["history"].push_back(h);
    g["log"] = log;
    json o;
    o["schema"] = 1;
    o["type"] = type;
    o["domain"] = 0;
    o["now_ns"] = wall_ns();
    o["groups"] = json::array();
    if (!health.is_null()) o["groups"].push_back(g);
    return o.dump();
  }
};

struct Args {
  std::string listen = "127.0.0.1:0";
  double isolate_after_s = 2.0;
  double duration_s = 20.0;
  int channel = 1;
  bool from_first_client = false;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "web_demo: " << why
            << "\nusage: web_demo [--listen IPV4:PORT] [--isolate-after-s S] [--duration-s S] [--channel ID]"
               " [--from-first-client]\n";
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--from-first-client") {
      a.from_first_client = true;
      continue;
    }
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
  if (a.isolate_after_s < 0.1 || a.duration_s <= 0) usage("--isolate-after-s >= 0.1 and --duration-s > 0");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  Feed feed;
  std::atomic<bool> client{false};  // a WebSocket client has connected (its snapshot was asked for)
  std::unique_ptr<fdi::monitor::WebServer> server;
  try {
    server = std::make_unique<fdi::monitor::WebServer>(
        args.listen, [&feed] { return feed.status("status"); }, [&feed, &client] {
          client = true;
          return feed.status("snapshot");
        });
  } catch (const std::exception& e) {
    std::cerr << "web_demo: " << e.what() << "\n";
    return 1;
  }
  std::cout << "url: " << server->url() << std::endl;

  std::mt19937 rng(22);
  std::normal_distribution<double> noise(0.0, 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto tick = std::chrono::milliseconds(100);
  const long isolate_after_ticks = std::lround(args.isolate_after_s * 10.0);
  long isolate_tick = args.from_first_client ? std::numeric_limits<long>::max() : isolate_after_ticks;
  long detect_tick = isolate_tick - 1;  // FAULT_DETECTED for one health period (0.1 s)
  const long end_tick = std::lround(args.duration_s * 10.0);
  std::string last_state;
  std::int64_t onset_ns = 0;
  for (long k = 0; k <= end_tick && !g_stop; ++k) {
    std::this_thread::sleep_until(t0 + k * tick);
    if (g_stop) break;
    if (args.from_first_client && isolate_tick == std::numeric_limits<long>::max() && client) {
      isolate_tick = k + isolate_after_ticks;
      detect_tick = isolate_tick - 1;
    }
    const std::int64_t now = wall_ns();
    const long epoch = k * kEpochsPerTick;
    const char* state = k >= isolate_tick ? "ISOLATED" : k >= detect_tick ? "FAULT_DETECTED" : "NOMINAL";
    const bool isolated = k >= isolate_tick;
    const bool detected = k >= detect_tick;
    if (k == detect_tick) onset_ns = now;
    double statistic = 0.3 * kThreshold * std::exp(0.15 * noise(rng));
    if (detected && !isolated) statistic = 4.5 * kThreshold;  // the fault, before its channel is excluded

    json channels = json::array();
    for (int c = 0; c < kChannels; ++c) {
      const bool faulty = c == args.channel && detected;
      channels.push_back({{"channel_id", c},
                          {"state", !faulty ? "OK" : isolated ? "ISOLATED" : "SUSPECT"},  // as fdi-monitor --json writes them
                          {"reason_mask", faulty ? 1 : 0},
                          {"rejected_samples", 0},
                          {"last_epoch", epoch}});
    }
    json h;
    h["schema"] = 1;
    h["type"] = "health";
    h["group_id"] = kGroup;
    h["state"] = state;
    h["message_seq"] = k;
    h["timestamp_ns"] = now;
    h["received_ns"] = now;
    h["quantity"] = "angular_rate_deg_s";
    h["statistic"] = statistic;
    h["threshold"] = kThreshold;
    h["can_detect"] = true;
    h["isolated_channel"] = isolated ? args.channel : -1;
    h["isolated_channels"] = isolated ? json::array({args.channel}) : json::array();
    h["isolation_delay_s"] = isolated ? json(0.1) : json(nullptr);
    h["detection_epoch"] = detected ? detect_tick * kEpochsPerTick : -1;
    h["last_epoch"] = epoch;
    h["strategy"] = "aux_sensor";
    h["strategy_disabled"] = false;
    h["strategy_error"] = "";
    h["gdop"] = isolated ? 1.62 : 1.41;
    h["channels"] = channels;
    h["rejected"] = {{"nan", 0},           {"inf", 0},          {"out_of_range", 0}, {"duplicate", 0},
                     {"out_of_order", 0},  {"unknown_channel", 0}, {"conflicting", 0}, {"unknown_group", 0},
                     {"incomplete_epochs", 0}, {"queue_overrun", 0}, {"undecodable", 0}};
    h["fault"] = {{"channel_id", detected ? args.channel : -1},
                  {"fault_class", detected ? "step" : "none"},
                  {"onset_epoch", detected ? detect_tick * kEpochsPerTick : -1},
                  {"onset_timestamp_ns", detected ? onset_ns : 0},
                  {"magnitude", detected ? 2.0 : 0.0},
                  {"slope_per_s", 0.0}};
    h["from"] = kOwner;

    const double ts = static_cast<double>(k) * 0.1;
    json r;
    r["schema"] = 1;
    r["type"] = "recovered";
    r["group_id"] = kGroup;
    r["epoch"] = epoch;
    r["input_epoch"] = epoch;
    r["state"] = state;
    r["quantity"] = "angular_rate_deg_s";
    r["estimate"] = {0.5 * std::sin(ts), 0.25 * std::cos(0.7 * ts), -0.1 + 0.01 * noise(rng)};
    r["channels_used_mask"] = isolated ? (0x1f & ~(1 << args.channel)) : 0x1f;
    r["gdop"] = h["gdop"];
    r["source_timestamp_ns"] = now;
    r["timestamp_ns"] = now;
    r["latency_ns"] = 150000;
    r["end_to_end_ns"] = 0;
    r["received_ns"] = now;
    r["from"] = kOwner;

    json cal = nullptr;
    if (k % 10 == 0) {
      cal = json::object();
      cal["schema"] = 1;
      cal["type"] = "calibration";
      cal["group_id"] = kGroup;
      cal["state"] = detected ? "frozen" : "tracking";
      cal["epoch"] = epoch;
      cal["timestamp_ns"] = now;
      cal["received_ns"] = now;
      cal["items"] = json::array();
      for (int c = 0; c < kChannels; ++c)
        cal["items"].push_back({{"name", "bias_deg_s"},
                                {"unit_id", -1},
                                {"channel_id", c},
                                {"value", 0.01 * (c + 1)},
                                {"sigma", 0.002}});
    }
    {
      std::lock_guard<std::mutex> lock(feed.mu);
      feed.health = h;
      feed.recovered = r;
      if (!cal.is_null()) feed.calibration = cal;
      feed.history.push_back({{"t_ns", now}, {"statistic", statistic}, {"threshold", kThreshold}});
      while (!feed.history.empty() && feed.history.front()["t_ns"].get<std::int64_t>() < now - 60'000'000'000LL)
        feed.history.pop_front();
      if (last_state != state) {
        feed.log.push_back({{"t_ns", now}, {"state", state}, {"isolated_channels", h["isolated_channels"]}});
        last_state = state;
      }
    }
    if (k == isolate_tick) std::cout << "isolated_ns: " << now << std::endl;
    server->broadcast(h.dump());
    server->broadcast(r.dump());
    if (!cal.is_null()) server->broadcast(cal.dump());
    if (k % 10 == 0) server->broadcast(json{{"type", "monitor"}, {"domain", 0}, {"now_ns", now}}.dump());
  }
  server.reset();  // closes every connection
  return 0;
}
