// fdi-monitor: subscribes to fdi/health and fdi/recovered and shows a live table per group,
// or (--json) prints one JSON object per received message, for scripts.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "dds_common.hpp"
#include "fdiPubSubTypes.h"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct Options {
  int domain = 0;
  bool json = false;
  double duration_s = 0.0;  // 0 = until SIGINT/SIGTERM
  std::string group;        // only this group ("" = all)
  long recovered_every = 1; // --json: print every Nth recovered message per group
};

std::string num(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no NaN/Inf
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}

std::string health_json(const fdi::msg::Health& h, std::int64_t rx_ns) {
  std::ostringstream o;
  o << "{\"type\":\"health\",\"group\":" << quoted(h.group_id().to_string()) << ",\"state\":\"" << fd::to_string(h.state())
    << "\",\"seq\":" << h.message_seq() << ",\"timestamp_ns\":" << h.timestamp_ns() << ",\"received_ns\":" << rx_ns
    << ",\"quantity\":\"" << fd::to_string(h.quantity()) << "\",\"statistic\":" << num(h.statistic())
    << ",\"threshold\":" << num(h.threshold()) << ",\"can_detect\":" << (h.can_detect() ? "true" : "false")
    << ",\"isolated_channel\":" << h.isolated_channel() << ",\"isolated_channels\":[";
  for (std::size_t i = 0; i < h.isolated_channels().size(); ++i) o << (i ? "," : "") << h.isolated_channels()[i];
  o << "],\"isolation_delay_s\":" << num(h.isolation_delay_s()) << ",\"detection_epoch\":" << h.detection_epoch()
    << ",\"last_epoch\":" << h.last_epoch() << ",\"strategy\":" << quoted(h.strategy().to_string())
    << ",\"strategy_disabled\":" << (h.strategy_disabled() ? "true" : "false")
    << ",\"strategy_error\":" << quoted(h.strategy_error().to_string()) << ",\"gdop\":" << num(h.gdop()) << ",\"channels\":[";
  for (std::size_t i = 0; i < h.channels().size(); ++i) {
    const auto& c = h.channels()[i];
    o << (i ? "," : "") << "{\"id\":" << c.channel_id() << ",\"state\":\"" << fd::to_string(c.state())
      << "\",\"reasons\":" << c.reason_mask() << ",\"rejected\":" << c.rejected_samples() << ",\"last_epoch\":" << c.last_epoch() << "}";
  }
  const auto& r = h.rejected();
  o << "],\"rejected\":{\"nan\":" << r.nan() << ",\"inf\":" << r.inf() << ",\"out_of_range\":" << r.out_of_range()
    << ",\"duplicate\":" << r.duplicate() << ",\"out_of_order\":" << r.out_of_order() << ",\"unknown_channel\":"
    << r.unknown_channel() << ",\"unknown_group\":" << r.unknown_group() << ",\"incomplete_epochs\":" << r.incomplete_epochs() << ",\"queue_overrun\":" << r.queue_overrun() << "}";
  const auto& f = h.fault();
  o << ",\"fault\":{\"channel\":" << f.channel_id() << ",\"class\":\"" << fd::to_string(f.fault_class())
    << "\",\"onset_epoch\":" << f.onset_epoch() << ",\"onset_timestamp_ns\":" << f.onset_timestamp_ns()
    << ",\"magnitude\":" << num(f.magnitude())
    << ",\"slope_per_s\":" << num(f.slope_per_s()) << "}}";
  return o.str();
}

std::string recovered_json(const fdi::msg::Recovered& m, std::int64_t rx_ns) {
  std::ostringstream o;
  o << "{\"type\":\"recovered\",\"group\":" << quoted(m.group_id().to_string()) << ",\"epoch\":" << m.epoch()
    << ",\"input_epoch\":" << m.input_epoch() << ",\"state\":\"" << fd::to_string(m.state()) << "\",\"quantity\":\""
    << fd::to_string(m.quantity()) << "\",\"estimate\":[" << num(m.estimate()[0]) << "," << num(m.estimate()[1]) << ","
    << num(m.estimate()[2]) << "],\"channels_used_mask\":" << m.channels_used_mask() << ",\"gdop\":" << num(m.gdop())
    << ",\"source_timestamp_ns\":" << m.source_timestamp_ns() << ",\"latency_ns\":" << m.latency_ns()
    << ",\"end_to_end_ns\":" << rx_ns - m.source_timestamp_ns() << "}";
  return o.str();
}

struct GroupView {
  fdi::msg::Health health;
  bool has_health = false;
  fdi::msg::Recovered rec;
  bool has_rec = false;
  long rec_count = 0;
  long rec_count_at_last_draw = 0;
  std::int64_t last_e2e_ns = 0;
};

class MonitorApp : public DataReaderListener {
 public:
  explicit MonitorApp(Options opt) : opt_(std::move(opt)) {
    participant_ = fd::create_participant(opt_.domain, "fdi-monitor");
    try {
      ht_ = TypeSupport(new fdi::msg::HealthPubSubType());
      rt_ = TypeSupport(new fdi::msg::RecoveredPubSubType());
      ht_.register_type(participant_);
      rt_.register_type(participant_);
      Topic* th = participant_->create_topic(fd::kHealthTopic, ht_.get_type_name(), TOPIC_QOS_DEFAULT);
      Topic* tr = participant_->create_topic(fd::kRecoveredTopic, rt_.get_type_name(), TOPIC_QOS_DEFAULT);
      Subscriber* sub = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
      if (!th || !tr || !sub) throw std::runtime_error("cannot create the DDS topics/subscriber");
      health_reader_ = sub->create_datareader(th, fd::health_reader_qos(), this, StatusMask::data_available());
      rec_reader_ = sub->create_datareader(tr, fd::recovered_reader_qos(), this, StatusMask::data_available());
      if (!health_reader_ || !rec_reader_) throw std::runtime_error("cannot create the DDS readers");
    } catch (...) {
      fd::destroy_participant(participant_);
      throw;
    }
  }
  ~MonitorApp() override {
    if (health_reader_) health_reader_->set_listener(nullptr);
    if (rec_reader_) rec_reader_->set_listener(nullptr);
    fd::destroy_participant(participant_);
  }

  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    std::lock_guard<std::mutex> lock(mu_);
    const std::int64_t rx = fd::wall_ns();
    if (reader == health_reader_) {
      fdi::msg::Health h;
      while (reader->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || !wanted(h.group_id().to_string())) continue;
        GroupView& v = groups_[h.group_id().to_string()];
        const bool changed = !v.has_health || v.health.state() != h.state() ||
                             v.health.isolated_channels().size() != h.isolated_channels().size();
        v.health = h;
        v.has_health = true;
        if (opt_.json) lines_.push_back(health_json(h, rx));
        else if (changed) events_.push_back(event_line(h));
      }
    } else {
      fdi::msg::Recovered m;
      while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || !wanted(m.group_id().to_string())) continue;
        GroupView& v = groups_[m.group_id().to_string()];
        v.rec = m;
        v.has_rec = true;
        v.last_e2e_ns = rx - m.source_timestamp_ns();
        if (opt_.json && v.rec_count % opt_.recovered_every == 0) lines_.push_back(recovered_json(m, rx));
        ++v.rec_count;
      }
    }
  }

  int run() {
    const bool tty = !opt_.json && isatty(STDOUT_FILENO);
    const auto t0 = std::chrono::steady_clock::now();
    auto last_draw = t0 - std::chrono::seconds(10);
    if (!opt_.json) std::cout << "fdi-monitor: domain " << opt_.domain << ", waiting for fdi/health and fdi/recovered..." << std::endl;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      std::deque<std::string> lines, events;
      {
        std::lock_guard<std::mutex> lock(mu_);
        lines.swap(lines_);
        events.swap(events_);
      }
      for (const auto& l : lines) std::cout << l << '\n';
      if (!lines.empty()) std::cout.flush();
      if (!opt_.json) {
        for (const auto& e : events) std::cout << e << '\n';
        if (now - last_draw >= std::chrono::milliseconds(tty ? 250 : 1000)) {
          draw(tty, std::chrono::duration<double>(now - last_draw).count());
          last_draw = now;
        }
      }
      if (opt_.duration_s > 0 && elapsed >= opt_.duration_s) break;
    }
    if (!opt_.json) draw(false, 1.0);
    std::cout.flush();
    return 0;
  }

 private:
  bool wanted(const std::string& g) const { return opt_.group.empty() || g == opt_.group; }

  static std::string fault_text(const fdi::msg::Health& h) {
    const auto& f = h.fault();
    if (f.channel_id() < 0 || f.fault_class() == fdi::msg::FAULT_NONE) return "";
    const char* unit = h.quantity() == fdi::msg::ANGULAR_RATE_DEG_S ? " deg/s" : " m/s^2";
    std::ostringstream o;
    o << "  fault: " << fd::to_string(f.fault_class()) << " in channel_id " << f.channel_id() << " from epoch "
      << f.onset_epoch() << ", " << num(f.magnitude()) << unit;
    if (f.fault_class() == fdi::msg::FAULT_RAMP) o << ", " << num(f.slope_per_s()) << unit << " per s";
    return o.str();
  }

  static std::string event_line(const fdi::msg::Health& h) {
    std::ostringstream o;
    o << ">> " << h.group_id().to_string() << ": " << fd::to_string(h.state());
    if (h.state() == fdi::msg::FAULT_DETECTED)
      o << "  (statistic " << num(h.statistic()) << " > threshold " << num(h.threshold()) << ", epoch " << h.detection_epoch() << ")";
    if (h.isolated_channel() >= 0)
      o << "  isolated sensor " << h.isolated_channel() + 1 << " (channel_id " << h.isolated_channel() << ") by "
        << h.strategy().to_string() << " after " << num(h.isolation_delay_s()) << " s";
    o << fault_text(h);
    return o.str();
  }

  void draw(bool tty, double period_s) {
    std::ostringstream o;
    std::lock_guard<std::mutex> lock(mu_);
    if (tty) o << "\x1b[H\x1b[2J";
    for (auto& [id, v] : groups_) {
      o << "group " << id;
      if (v.has_health) {
        const auto& h = v.health;
        const bool gyro = h.quantity() == fdi::msg::ANGULAR_RATE_DEG_S;
        o << "  [" << fd::to_string(h.state()) << "]  strategy " << (h.strategy().size() ? h.strategy().to_string() : "none")
          << "  statistic " << num(h.statistic()) << " / threshold " << num(h.threshold()) << (gyro ? " deg/s" : " m/s^2");
        if (h.isolated_channel() >= 0) o << "  isolated sensor " << h.isolated_channel() + 1 << " after " << num(h.isolation_delay_s()) << " s";
        o << fault_text(h);
        o << "\n  sensors:";
        for (const auto& c : h.channels()) o << "  " << c.channel_id() + 1 << ":" << fd::to_string(c.state());
        const auto& r = h.rejected();
        const auto rejected = r.nan() + r.inf() + r.out_of_range() + r.duplicate() + r.out_of_order() + r.unknown_channel();
        o << "  | rejected " << rejected << " (unknown group " << r.unknown_group() << ")";
      } else {
        o << "  (no health yet)";
      }
      if (v.has_rec) {
        const auto& e = v.rec.estimate();
        const double rate = static_cast<double>(v.rec_count - v.rec_count_at_last_draw) / std::max(period_s, 1e-3);
        o << "\n  recovered epoch " << v.rec.epoch() << ": [" << num(e[0]) << ", " << num(e[1]) << ", " << num(e[2]) << "]"
          << "  sensors used " << used(v.rec.channels_used_mask()) << "  GDOP " << num(v.rec.gdop()) << "  "
          << static_cast<long>(rate) << " msg/s  latency " << num(static_cast<double>(v.last_e2e_ns) * 1e-6) << " ms";
        v.rec_count_at_last_draw = v.rec_count;
      }
      o << "\n";
    }
    std::cout << o.str() << std::flush;
  }

  static std::string used(std::uint64_t mask) {
    std::string s = "{";
    for (int i = 0; i < 64; ++i)
      if ((mask >> i) & 1U) s += (s.size() > 1 ? "," : "") + std::to_string(i + 1);
    return s + "}";
  }

  Options opt_;
  DomainParticipant* participant_ = nullptr;
  TypeSupport ht_, rt_;
  DataReader* health_reader_ = nullptr;
  DataReader* rec_reader_ = nullptr;
  std::mutex mu_;
  std::map<std::string, GroupView> groups_;
  std::deque<std::string> lines_, events_;
};

const char* kUsage =
    "usage: fdi-monitor [--domain N] [--json] [--duration S] [--group ID] [--recovered-every N]\n"
    "\n"
    "Subscribes to fdi/health and fdi/recovered and shows a live table per group (sensor numbers\n"
    "are 1-based: sensor = channel_id + 1). A late joiner gets each group's current health at once.\n"
    "\n"
    "  --domain N           DDS domain id 0..232 (default 0)\n"
    "  --json               one JSON object per received message, one per line, instead of the table\n"
    "  --duration S         exit after S seconds (default: run until SIGINT/SIGTERM)\n"
    "  --group ID           only this group\n"
    "  --recovered-every N  with --json, print every Nth recovered message of a group (default 1)\n"
    "  -h, --help           this text\n";

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--domain") opt.domain = fd::parse_domain(value());
      else if (a == "--json") opt.json = true;
      else if (a == "--duration") opt.duration_s = fd::parse_positive(a, value(), "seconds > 0");
      else if (a == "--group") opt.group = value();
      else if (a == "--recovered-every") {
        const std::string v = value();
        opt.recovered_every = std::atol(v.c_str());
        if (opt.recovered_every < 1) throw std::invalid_argument("--recovered-every: expected a whole number >= 1, got '" + v + "'");
      } else throw std::invalid_argument("unknown argument '" + a + "'");
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-monitor: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    fd::load_profiles();
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-monitor: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    MonitorApp app(opt);
    return app.run();
  } catch (const std::exception& e) {
    std::cerr << "fdi-monitor: " << e.what() << "\n";
    return 1;
  }
}
