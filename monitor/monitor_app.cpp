#include "monitor_app.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "fdi/model/reject_categories.hpp"
#include "json_output.hpp"

#include <nlohmann/json.hpp>

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace fdi::monitor {

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no NaN/Inf
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string fault_text(const fdi::msg::Health& h) {
  const auto& f = h.fault();
  if (f.channel_id() < 0 || f.fault_class() == fdi::msg::FAULT_NONE) return "";
  const char* unit = h.quantity() == fdi::msg::ANGULAR_RATE_DEG_S ? " deg/s" : " m/s^2";
  std::ostringstream o;
  o << "  fault: " << fd::to_string(f.fault_class()) << " in channel_id " << f.channel_id() << " from epoch "
    << f.onset_epoch() << ", " << num(f.magnitude()) << unit;
  if (f.fault_class() == fdi::msg::FAULT_RAMP) o << ", " << num(f.slope_per_s()) << unit << " per s";
  return o.str();
}

std::string event_line(const fdi::msg::Health& h) {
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

std::string calibration_event_line(const fdi::msg::Calibration& c) {
  std::ostringstream o;
  o << ">> " << c.group_id().to_string() << ": calibration " << fd::to_string(c.state()) << " (epoch " << c.epoch() << ", "
    << c.items().size() << " estimates)";
  return o.str();
}

/// The calibration's estimates, one line per unit (or per channel outside a unit).
std::string calibration_text(const fdi::msg::Calibration& c) {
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

std::string used(std::uint64_t mask) {
  std::string s = "{";
  for (int i = 0; i < 64; ++i)
    if ((mask >> i) & 1U) s += (s.size() > 1 ? "," : "") + std::to_string(i + 1);
  return s + "}";
}

}  // namespace

MonitorApp::MonitorApp(Options opt) : opt_(std::move(opt)) {
  if (!opt_.record_path.empty()) recorder_ = std::make_unique<Recorder>(opt_.record_path);
  join();
  if (!opt_.web_listen.empty()) {
    web_ = std::make_unique<WebServer>(
        opt_.web_listen, [this] { return status_json("status"); }, [this] { return status_json("snapshot"); });
    std::cerr << "fdi-monitor: dashboard at " << web_->url() << std::endl;
  }
}

MonitorApp::~MonitorApp() {
  web_.reset();  // first: its thread reads groups_
  leave();
  if (recorder_) {
    recorder_->close();  // the summary and footer: the file is whole
    std::cerr << "fdi-monitor: recorded " << recorder_->messages() << " message(s) to " << recorder_->path() << std::endl;
  }
}

void MonitorApp::join() {
  // The services' lease, and a new participant after a stall longer than it: as fdi-sim
  // (SimApp::join).
  auto d = std::make_unique<fd::Domain>(opt_.domain, "fdi-monitor", opt_.security, fd::service_participant_lease_ms(opt_.security.enabled()));
  {
    std::lock_guard<std::mutex> lock(mu_);
    domain_ = std::move(d);
  }
  const fd::Ownership own = opt_.exclusive ? fd::Ownership::exclusive : fd::Ownership::shared;
  health_reader_ = domain_->make_health_reader(this, StatusMask::data_available(), own);
  rec_reader_ = domain_->make_recovered_reader(this, StatusMask::data_available(), own);
  calibration_reader_ = domain_->make_calibration_reader(this, StatusMask::data_available(), own);
  if (opt_.record_samples) {
    fd::SampleQos q;
    q.deadline_ms = 24L * 3600 * 1000;  // a recorder asks for no deadline of its own (any writer's offer matches)
    sample_reader_ = domain_->make_sample_reader(q, this, StatusMask::data_available());
    unit_sample_reader_ = domain_->make_unit_sample_reader(q, this, StatusMask::data_available());
  }
}

void MonitorApp::leave() {
  // Domain::retire: every listener off, then each reader deleted; the pointers are kept until
  // then (on_data_available tells the readers apart by them)
  fd::Domain::retire({health_reader_.load(), rec_reader_.load(), calibration_reader_.load(), sample_reader_.load(), unit_sample_reader_.load()});
  for (auto* r : {&health_reader_, &rec_reader_, &calibration_reader_, &sample_reader_, &unit_sample_reader_}) r->store(nullptr);
  // taken out under mu_, destroyed outside it: a participant's teardown takes Fast DDS's locks,
  // which its data callbacks hold when they take mu_ (TSan: lock-order inversion)
  std::unique_ptr<fd::Domain> old;
  {
    std::lock_guard<std::mutex> lock(mu_);
    old = std::move(domain_);
  }
  old.reset();
}

void MonitorApp::rejoin(std::int64_t stalled_ns) {
  std::cerr << "fdi-monitor: " << fd::rejoin_text(stalled_ns, domain_->announced_lease_ms()) << std::endl;
  leave();
  join();
}

void MonitorApp::on_data_available(DataReader* reader) {
  SampleInfo info;
  std::lock_guard<std::mutex> lock(mu_);
  const std::int64_t rx = fd::wall_ns();
  const bool lines = opt_.json || web_;  // the --json lines, also what the dashboard is sent
  if (reader == health_reader_) {
    fdi::msg::Health h;
    while (reader->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !wanted(h.group_id().to_string())) continue;
      if (recorder_) recorder_->health(h, rx);
      GroupView& v = groups_[h.group_id().to_string()];
      const bool changed = !v.has_health || v.health.state() != h.state() ||
                           v.health.isolated_channels().size() != h.isolated_channels().size();
      v.health = h;
      v.has_health = true;
      const std::string line = lines ? health_json(h, rx, domain_->name_of(info.publication_handle)) : std::string();
      if (opt_.json) lines_.push_back(line);
      else if (changed) events_.push_back(event_line(h));
      if (web_) {
        v.health_line = line;
        v.owner = domain_->name_of(info.publication_handle);
        note_for_web(v, h, changed, rx);
        web_->broadcast(line);
      }
    }
  } else if (reader == calibration_reader_) {
    fdi::msg::Calibration c;
    while (reader->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !wanted(c.group_id().to_string())) continue;
      if (recorder_) recorder_->calibration(c, rx);
      GroupView& v = groups_[c.group_id().to_string()];
      const bool changed = !v.has_calibration || v.calibration.state() != c.state();
      v.calibration = c;
      v.has_calibration = true;
      const std::string line = lines ? calibration_json(c, rx) : std::string();
      if (opt_.json) lines_.push_back(line);
      else if (changed) events_.push_back(calibration_event_line(c));
      if (web_) {
        v.calibration_line = line;
        web_->broadcast(line);
      }
    }
  } else if (reader == rec_reader_) {
    fdi::msg::Recovered m;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !wanted(m.group_id().to_string())) continue;
      if (recorder_) recorder_->recovered(m, rx);
      GroupView& v = groups_[m.group_id().to_string()];
      v.rec = m;
      v.has_rec = true;
      v.last_e2e_ns = rx - m.source_timestamp_ns();
      const bool printed = opt_.json && v.rec_count % opt_.recovered_every == 0;
      constexpr std::int64_t kPagePeriodNs = 100'000'000;  // the page gets at most 10 estimates per s and group
      const bool pushed = web_ && rx - v.recovered_pushed_ns >= kPagePeriodNs;
      if (printed || pushed) {
        const std::string line = recovered_json(m, rx, domain_->name_of(info.publication_handle));
        if (printed) lines_.push_back(line);
        if (pushed) {
          v.recovered_line = line;
          v.recovered_pushed_ns = rx;
          web_->broadcast(line);
        }
      }
      ++v.rec_count;
    }
  } else if (reader == sample_reader_) {
    fdi::msg::Sample m;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data && recorder_ && wanted(m.group_id().to_string())) recorder_->sample(m, rx);
  } else if (reader == unit_sample_reader_) {
    fdi::msg::UnitSample m;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data && recorder_ && wanted(m.group_id().to_string())) recorder_->unit_sample(m, rx);
  }
}

void MonitorApp::note_for_web(GroupView& v, const fdi::msg::Health& h, bool changed, std::int64_t rx_ns) {
  constexpr std::int64_t kHistoryNs = 60'000'000'000;  // the chart's 60 s
  constexpr std::size_t kLogEntries = 200;
  v.health_rx_ns = rx_ns;
  v.history.push_back({rx_ns, h.statistic(), h.threshold()});
  while (!v.history.empty() && rx_ns - v.history.front().t_ns > kHistoryNs) v.history.pop_front();
  if (changed) {
    v.log.push_back({rx_ns, fd::to_string(h.state()), h.isolated_channels()});
    if (v.log.size() > kLogEntries) v.log.pop_front();
  }
}

std::string MonitorApp::status_json(const char* type) {
  constexpr std::int64_t kStaleNs = 3'000'000'000;  // no health for this long: shown as stale
  auto parsed = [](const std::string& line) { return line.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json::parse(line); };
  auto finite = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json o;
  o["schema"] = kJsonSchema;
  o["type"] = type;
  o["domain"] = opt_.domain;
  const std::int64_t now = fd::wall_ns();
  o["now_ns"] = now;
  nlohmann::ordered_json groups = nlohmann::ordered_json::array();
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [id, v] : groups_) {
    nlohmann::ordered_json g;
    g["group_id"] = id;
    g["stale"] = !v.has_health || now - v.health_rx_ns > kStaleNs;
    g["owner"] = v.owner;
    g["health"] = parsed(v.health_line);
    g["recovered"] = parsed(v.recovered_line);
    g["calibration"] = parsed(v.calibration_line);
    nlohmann::ordered_json history = nlohmann::ordered_json::array();
    for (const HistoryPoint& p : v.history) history.push_back({{"t_ns", p.t_ns}, {"statistic", finite(p.statistic)}, {"threshold", finite(p.threshold)}});
    g["history"] = history;
    nlohmann::ordered_json log = nlohmann::ordered_json::array();
    for (const LogEntry& e : v.log) log.push_back({{"t_ns", e.t_ns}, {"state", e.state}, {"isolated_channels", e.isolated_channels}});
    g["log"] = log;
    groups.push_back(g);
  }
  o["groups"] = groups;
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

int MonitorApp::run() {
  const bool tty = !opt_.json && isatty(STDOUT_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_draw = t0 - std::chrono::seconds(10);
  if (!opt_.json)
    std::cout << "fdi-monitor: domain " << opt_.domain << ", waiting for fdi/health, fdi/recovered and fdi/calibration..." << std::endl;
  bool met = false;  // --expect's state reached, as of the lines printed
  bool timed_out = false;
  auto last_beat = t0 - std::chrono::seconds(10);
  while (!stop_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (const std::int64_t stalled_ns = stall_clock_.take_stall_past(domain_->announced_lease_ms())) rejoin(stalled_ns);
    const auto now = std::chrono::steady_clock::now();
    if (web_ && now - last_beat >= std::chrono::seconds(1)) {  // the page tells a live feed from a dead one by it
      nlohmann::ordered_json beat{{"type", "monitor"}, {"domain", opt_.domain}, {"now_ns", fd::wall_ns()}};
      web_->broadcast(beat.dump());
      last_beat = now;
    }
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    std::deque<std::string> lines, events;
    {
      std::lock_guard<std::mutex> lock(mu_);
      lines.swap(lines_);
      events.swap(events_);
      met = !opt_.expect.empty() && expectation_met_locked();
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
    if (met) break;
    if (opt_.duration_s > 0 && elapsed >= opt_.duration_s) {
      timed_out = true;
      break;
    }
  }
  if (!opt_.json) draw(false, 1.0);
  std::cout.flush();
  const std::string domain = "on domain " + std::to_string(opt_.domain);
  const std::string when = timed_out ? " within " + num(opt_.duration_s) + " s" : " before the stop";
  if (!opt_.expect.empty()) {
    if (met) return 0;
    const std::string seen = states_seen();
    std::cerr << "fdi-monitor: " << (opt_.group.empty() ? "not every group " : "group " + opt_.group + " not ") << opt_.expect << " "
              << domain << when << (seen.empty() ? ": no health message" : "; last seen: " + seen) << std::endl;
    return 1;
  }
  if (timed_out && !any_health()) {
    std::cerr << "fdi-monitor: no health message " << domain << (opt_.group.empty() ? "" : " for group " + opt_.group) << when
              << std::endl;
    return 1;
  }
  return 0;
}

bool MonitorApp::any_health() {
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [id, v] : groups_)
    if (v.has_health) return true;
  return false;
}

bool MonitorApp::expectation_met_locked() const {
  bool any = false;
  for (const auto& [id, v] : groups_) {
    if (!v.has_health) continue;
    if (opt_.expect != fd::to_string(v.health.state())) return false;
    any = true;
  }
  return any;
}

std::string MonitorApp::states_seen() {
  std::lock_guard<std::mutex> lock(mu_);
  std::string s;
  for (const auto& [id, v] : groups_)
    if (v.has_health) s += (s.empty() ? "" : ", ") + id + " " + fd::to_string(v.health.state());
  return s;
}

void MonitorApp::draw(bool tty, double period_s) {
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
      std::uint64_t rejected = 0;
#define FDI_ADD_REJECTED(name) rejected += r.name();
      FDI_SAMPLE_REJECT_CATEGORIES(FDI_ADD_REJECTED)
#undef FDI_ADD_REJECTED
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

}  // namespace fdi::monitor
