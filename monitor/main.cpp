// fdi-monitor: subscribes to fdi/health, fdi/recovered and fdi/calibration and shows a live
// table per group, or (--json) prints one JSON object per received message, for scripts.
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <unistd.h>

#include <nlohmann/json.hpp>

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

#include "fdi/dds/cli.hpp"
#include "fdi/dds/domain.hpp"
#include "fdi/dds/security_check.hpp"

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
  std::string security_file;           // --security FILE
  fdi::config::SecurityConfig security; // loaded from it (off when none)
};

std::string num(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no NaN/Inf
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

/// A JSON number, or null for NaN/Inf (JSON has neither).
nlohmann::ordered_json jnum(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

std::string health_json(const fdi::msg::Health& h, std::int64_t rx_ns, const std::string& from) {
  nlohmann::ordered_json channels = nlohmann::ordered_json::array();
  for (const auto& c : h.channels())
    channels.push_back({{"id", c.channel_id()}, {"state", fd::to_string(c.state())}, {"reasons", c.reason_mask()},
                        {"rejected", c.rejected_samples()}, {"last_epoch", c.last_epoch()}});
  const auto& r = h.rejected();
  const auto& f = h.fault();
  // ordered_json: the fields in the order the scripts and the docs show them
  nlohmann::ordered_json o;
  o["type"] = "health";
  o["group"] = h.group_id().to_string();
  o["state"] = fd::to_string(h.state());
  o["seq"] = h.message_seq();
  o["timestamp_ns"] = h.timestamp_ns();
  o["received_ns"] = rx_ns;
  o["quantity"] = fd::to_string(h.quantity());
  o["statistic"] = jnum(h.statistic());
  o["threshold"] = jnum(h.threshold());
  o["can_detect"] = h.can_detect();
  o["isolated_channel"] = h.isolated_channel();
  o["isolated_channels"] = h.isolated_channels();
  o["isolation_delay_s"] = jnum(h.isolation_delay_s());
  o["detection_epoch"] = h.detection_epoch();
  o["last_epoch"] = h.last_epoch();
  o["strategy"] = h.strategy().to_string();
  o["strategy_disabled"] = h.strategy_disabled();
  o["strategy_error"] = h.strategy_error().to_string();
  o["gdop"] = jnum(h.gdop());
  o["channels"] = channels;
  o["rejected"] = {{"nan", r.nan()}, {"inf", r.inf()}, {"out_of_range", r.out_of_range()}, {"duplicate", r.duplicate()},
                   {"out_of_order", r.out_of_order()}, {"unknown_channel", r.unknown_channel()},
                   {"unknown_group", r.unknown_group()}, {"incomplete_epochs", r.incomplete_epochs()},
                   {"queue_overrun", r.queue_overrun()}, {"conflicting", r.conflicting()},
                   {"undecodable", r.undecodable()}};
  nlohmann::ordered_json fault;
  fault["channel"] = f.channel_id();
  fault["class"] = fd::to_string(f.fault_class());
  fault["onset_epoch"] = f.onset_epoch();
  fault["onset_timestamp_ns"] = f.onset_timestamp_ns();
  fault["magnitude"] = jnum(f.magnitude());
  fault["slope_per_s"] = jnum(f.slope_per_s());
  o["fault"] = fault;
  o["from"] = from;  // the writing participant's name (a service's config name): who owns the group now
  // replace: a string that is not valid UTF-8 (a foreign writer's group id) never throws
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string recovered_json(const fdi::msg::Recovered& m, std::int64_t rx_ns, const std::string& from) {
  nlohmann::ordered_json o;
  o["type"] = "recovered";
  o["group"] = m.group_id().to_string();
  o["epoch"] = m.epoch();
  o["input_epoch"] = m.input_epoch();
  o["state"] = fd::to_string(m.state());
  o["quantity"] = fd::to_string(m.quantity());
  o["estimate"] = {jnum(m.estimate()[0]), jnum(m.estimate()[1]), jnum(m.estimate()[2])};
  o["channels_used_mask"] = m.channels_used_mask();
  o["gdop"] = jnum(m.gdop());
  o["source_timestamp_ns"] = m.source_timestamp_ns();
  o["latency_ns"] = m.latency_ns();
  o["end_to_end_ns"] = rx_ns - m.source_timestamp_ns();
  o["received_ns"] = rx_ns;
  o["from"] = from;
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string calibration_json(const fdi::msg::Calibration& c, std::int64_t rx_ns) {
  nlohmann::ordered_json items = nlohmann::ordered_json::array();
  for (const auto& i : c.items())
    items.push_back({{"name", i.name().to_string()}, {"unit_id", i.unit_id()}, {"channel_id", i.channel_id()},
                     {"value", jnum(i.value())}, {"sigma", jnum(i.sigma())}});
  nlohmann::ordered_json o;
  o["type"] = "calibration";
  o["group"] = c.group_id().to_string();
  o["state"] = fd::to_string(c.state());
  o["epoch"] = c.epoch();
  o["timestamp_ns"] = c.timestamp_ns();
  o["received_ns"] = rx_ns;
  o["items"] = items;
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

struct GroupView {
  fdi::msg::Health health;
  bool has_health = false;
  fdi::msg::Recovered rec;
  bool has_rec = false;
  long rec_count = 0;
  long rec_count_at_last_draw = 0;
  std::int64_t last_e2e_ns = 0;
  fdi::msg::Calibration calibration;
  bool has_calibration = false;
};

class MonitorApp : public DataReaderListener {
 public:
  explicit MonitorApp(Options opt) : opt_(std::move(opt)), domain_(opt_.domain, "fdi-monitor", opt_.security) {
    health_reader_ = domain_.make_health_reader(this, StatusMask::data_available());
    rec_reader_ = domain_.make_recovered_reader(this, StatusMask::data_available());
    calibration_reader_ = domain_.make_calibration_reader(this, StatusMask::data_available());
  }
  ~MonitorApp() override {
    for (DataReader* r : {health_reader_.load(), rec_reader_.load(), calibration_reader_.load()})
      if (r) r->set_listener(nullptr);
  }
  MonitorApp(const MonitorApp&) = delete;
  MonitorApp& operator=(const MonitorApp&) = delete;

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
        if (opt_.json) lines_.push_back(health_json(h, rx, domain_.name_of(info.publication_handle)));
        else if (changed) events_.push_back(event_line(h));
      }
    } else if (reader == calibration_reader_) {
      fdi::msg::Calibration c;
      while (reader->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || !wanted(c.group_id().to_string())) continue;
        GroupView& v = groups_[c.group_id().to_string()];
        const bool changed = !v.has_calibration || v.calibration.state() != c.state();
        v.calibration = c;
        v.has_calibration = true;
        if (opt_.json) lines_.push_back(calibration_json(c, rx));
        else if (changed) events_.push_back(calibration_event_line(c));
      }
    } else {
      fdi::msg::Recovered m;
      while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || !wanted(m.group_id().to_string())) continue;
        GroupView& v = groups_[m.group_id().to_string()];
        v.rec = m;
        v.has_rec = true;
        v.last_e2e_ns = rx - m.source_timestamp_ns();
        if (opt_.json && v.rec_count % opt_.recovered_every == 0) lines_.push_back(recovered_json(m, rx, domain_.name_of(info.publication_handle)));
        ++v.rec_count;
      }
    }
  }

  int run() {
    const bool tty = !opt_.json && isatty(STDOUT_FILENO);
    const auto t0 = std::chrono::steady_clock::now();
    auto last_draw = t0 - std::chrono::seconds(10);
    if (!opt_.json)
      std::cout << "fdi-monitor: domain " << opt_.domain << ", waiting for fdi/health, fdi/recovered and fdi/calibration..." << std::endl;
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

  static std::string calibration_event_line(const fdi::msg::Calibration& c) {
    std::ostringstream o;
    o << ">> " << c.group_id().to_string() << ": calibration " << fd::to_string(c.state()) << " (epoch " << c.epoch() << ", "
      << c.items().size() << " estimates)";
    return o.str();
  }

  /// The calibration's estimates, one line per unit (or per channel outside a unit).
  static std::string calibration_text(const fdi::msg::Calibration& c) {
    std::ostringstream o;
    o << "\n  calibration: " << fd::to_string(c.state()) << " at epoch " << c.epoch();
    std::map<std::pair<int, int>, std::string> lines;  // (unit_id, channel_id of a channel outside a unit)
    for (const auto& i : c.items()) {
      std::string& l = lines[{i.unit_id(), i.unit_id() >= 0 ? -1 : i.channel_id()}];
      l += (l.empty() ? "" : ", ") + std::string(i.channel_id() >= 0 && i.unit_id() >= 0 ? "ch " + std::to_string(i.channel_id()) + " " : "") +
           i.name().to_string() + " " + num(i.value()) + " +- " + num(i.sigma());
    }
    for (const auto& [key, text] : lines) {
      o << "\n    ";
      if (key.first >= 0) o << "unit_id " << key.first << ": ";
      else if (key.second >= 0) o << "channel_id " << key.second << ": ";
      o << text;
    }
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
        const auto rejected = r.nan() + r.inf() + r.out_of_range() + r.duplicate() + r.out_of_order() + r.unknown_channel() + r.conflicting();
        o << "  | rejected " << rejected << " (unknown group " << r.unknown_group() << ")";
        if (r.undecodable() > 0) o << "  UNDECODABLE: " << r.undecodable() << " sample(s)";
        if (r.conflicting() > 0) o << "  CONFLICTING SOURCES: " << r.conflicting() << " sample(s)";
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
      if (v.has_calibration) o << calibration_text(v.calibration);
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
  fd::Domain domain_;
  // atomic: the first readers' callbacks compare against the later ones while the constructor
  // still makes them (TSan: on_data_available read calibration_reader_ as it was written)
  std::atomic<DataReader*> health_reader_{nullptr};
  std::atomic<DataReader*> rec_reader_{nullptr};
  std::atomic<DataReader*> calibration_reader_{nullptr};
  std::mutex mu_;
  std::map<std::string, GroupView> groups_;
  std::deque<std::string> lines_, events_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli(
      "Subscribes to fdi/health, fdi/recovered and fdi/calibration and shows a live table per group\n"
      "(sensor numbers are 1-based: sensor = channel_id + 1). A late joiner gets each group's current\n"
      "health and calibration at once.",
      "fdi-monitor");
  fdi::cli::conventions(cli);
  Options opt;
  fd::add_domain_option(cli, opt.domain, "DDS domain id 0..232 (default 0)");
  cli.add_flag("--json", opt.json, "one JSON object per received message, one per line, instead of the table");
  cli.add_option("--duration", opt.duration_s, "exit after S seconds (default: run until SIGINT/SIGTERM)")
      ->type_name("S")
      ->check(fd::positive_number("seconds > 0"));
  cli.add_option("--group", opt.group, "only this group")->type_name("ID");
  cli.add_option("--recovered-every", opt.recovered_every, "with --json, print every Nth recovered message of a group (default 1)")
      ->type_name("N")
      ->transform(fd::whole_number(1, 1000000000, "a whole number >= 1"));
  fd::add_security_option(cli, opt.security_file);
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  try {
    if (!opt.security_file.empty()) opt.security = fdi::config::load_security(opt.security_file);
    fd::load_profiles();
  } catch (const fdi::config::ConfigError& e) {
    std::cerr << "fdi-monitor: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-monitor: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    MonitorApp app(opt);
    return app.run();
  } catch (const fd::SecurityError& e) {  // a bad security file: a config error
    std::cerr << "fdi-monitor: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fdi-monitor: " << e.what() << "\n";
    return 1;
  }
}
