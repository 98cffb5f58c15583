// fdi-service: subscribes to per-channel samples, runs each group's FDI chain with the plugin
// its config names, publishes health (on change + heartbeat) and one recovered estimate per epoch.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "dds_common.hpp"
#include "default_paths.hpp"
#include "fdi/plugin_host.hpp"
#include "fdiPubSubTypes.h"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct HandleLess {
  bool operator()(const InstanceHandle_t& a, const InstanceHandle_t& b) const {
    return std::memcmp(a.value, b.value, sizeof(a.value)) < 0;
  }
};

/// One item handed from the DDS listener thread to the processing thread.
struct Event {
  enum class Kind { sample, lost } kind = Kind::sample;
  int group = -1;
  int channel = -1;
  std::uint64_t epoch = 0;
  double value = 0.0;
  std::int64_t timestamp_ns = 0;
  std::int64_t arrival_ns = 0;
  std::uint32_t reason = 0;
};

class ServiceApp : public DataReaderListener {
 public:
  ServiceApp(fdi::config::ServiceConfig cfg, int domain) : cfg_(std::move(cfg)) {
    for (const auto& g : cfg_.groups) {
      std::unique_ptr<fdi::IsolationStrategy> strategy;
      if (!g.group.isolation.plugin.empty()) strategy = fdi::make_strategy_factory(g.group)();  // throws PluginError
      Group grp;
      grp.cfg = g;
      grp.mon = std::make_unique<fdi::GroupMonitor>(g.id, g.group, std::move(strategy), cfg_.alignment);
      groups_.push_back(std::move(grp));
      ids_.push_back(g.id);
    }
    known_.resize(groups_.size() * kMaxChannels);
    participant_ = fd::create_participant(domain, cfg_.name);
    try {
      sample_type_ = TypeSupport(new fdi::msg::SamplePubSubType());
      health_type_ = TypeSupport(new fdi::msg::HealthPubSubType());
      recovered_type_ = TypeSupport(new fdi::msg::RecoveredPubSubType());
      sample_type_.register_type(participant_);
      health_type_.register_type(participant_);
      recovered_type_.register_type(participant_);
      Topic* ts = participant_->create_topic(fd::kSampleTopic, sample_type_.get_type_name(), TOPIC_QOS_DEFAULT);
      Topic* th = participant_->create_topic(fd::kHealthTopic, health_type_.get_type_name(), TOPIC_QOS_DEFAULT);
      Topic* tr = participant_->create_topic(fd::kRecoveredTopic, recovered_type_.get_type_name(), TOPIC_QOS_DEFAULT);
      if (!ts || !th || !tr) throw std::runtime_error("cannot create the DDS topics");
      Publisher* pub = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
      Subscriber* sub = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
      if (!pub || !sub) throw std::runtime_error("cannot create the DDS publisher/subscriber");
      health_writer_ = pub->create_datawriter(th, fd::health_writer_qos());
      recovered_writer_ = pub->create_datawriter(tr, fd::recovered_writer_qos());
      fd::SampleQos sq;
      sq.deadline_ms = cfg_.deadline_ms;
      sq.liveliness_lease_ms = cfg_.liveliness_lease_ms;
      sq.depth = std::max(64, cfg_.alignment.buffer_epochs);
      reader_ = sub->create_datareader(ts, fd::sample_reader_qos(sq), this, StatusMask::all());
      if (!health_writer_ || !recovered_writer_ || !reader_) throw std::runtime_error("cannot create the DDS readers/writers");
    } catch (...) {
      fd::destroy_participant(participant_);
      throw;
    }
    spdlog::info("fdi-service '{}' on domain {} (participant id {} requested): {} group(s), deadline {} ms, heartbeat {} ms", cfg_.name,
                 domain, participant_->get_qos().wire_protocol().participant_id, groups_.size(), cfg_.deadline_ms,
                 cfg_.heartbeat_ms);
    for (const auto& g : groups_)
      spdlog::info("group {}: {} mains + {} helper(s), {} ({}), strategy {}", g.cfg.id, g.cfg.group.h.rows(),
                   g.cfg.group.helper_count, fdi::config::to_string(g.cfg.quantity), fdi::config::unit_of(g.cfg.quantity),
                   g.cfg.group.isolation.plugin.empty() ? "none" : g.cfg.group.isolation.plugin);
  }

  ~ServiceApp() override {
    if (reader_) reader_->set_listener(nullptr);
    fd::destroy_participant(participant_);
  }

  void run() {
    std::vector<Event> batch;
    std::vector<fdi::RecoveredEstimate> est;
    fdi::msg::Recovered rec;
    while (!g_stop.load()) {
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait_for(lock, std::chrono::milliseconds(5), [&] { return !queue_.empty() || g_stop.load(); });
        batch.assign(queue_.begin(), queue_.end());
        queue_.clear();
      }
      for (const Event& e : batch) {
        Group& g = groups_[static_cast<std::size_t>(e.group)];
        if (e.kind == Event::Kind::lost) {
          g.mon->on_channel_lost(e.channel, e.reason, e.arrival_ns);
          continue;
        }
        const auto v = g.mon->on_sample(e.channel, e.epoch, e.value, e.timestamp_ns, e.arrival_ns);
        if (v != fdi::SampleVerdict::accepted) ++g.rejected_since_log;
      }
      const std::int64_t now = fd::steady_ns();
      for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
        Group& g = groups_[gi];
        est.clear();
        g.mon->process(now, est);
        for (const auto& e : est) publish_recovered(g, e, rec);
        const bool changed = g.mon->changed_since_published(now);  // computes the health at now
        const fdi::GroupHealth& h = g.mon->last_health();
        if (changed) log_changes(g, h);
        if (changed || now - g.last_health_ns >= cfg_.heartbeat_ms * 1'000'000) publish_health(g, h, now);
        if (g.rejected_since_log > 0 && now - g.last_reject_log_ns >= 1'000'000'000) {
          const auto& r = h.rejected;
          spdlog::warn("group {}: {} sample(s) rejected in the last second (totals: nan {}, inf {}, out_of_range {}, "
                       "duplicate {}, out_of_order {}, unknown_channel {})", g.cfg.id, g.rejected_since_log, r.nan, r.inf,
                       r.out_of_range, r.duplicate, r.out_of_order, r.unknown_channel);
          g.rejected_since_log = 0;
          g.last_reject_log_ns = now;
        }
      }
      const auto overrun = overrun_.load();
      if (overrun != overrun_logged_) {
        spdlog::error("the processing thread fell {} sample(s) behind its bounded queue; the oldest were dropped", overrun - overrun_logged_);
        overrun_logged_ = overrun;
      }
      const auto unknown = unknown_group_.load();
      if (unknown != unknown_logged_ && now - last_unknown_log_ns_ >= 1'000'000'000) {
        spdlog::warn("{} sample(s) for group ids this service does not run (last: '{}')", unknown - unknown_logged_, last_unknown_id());
        unknown_logged_ = unknown;
        last_unknown_log_ns_ = now;
      }
    }
    spdlog::info("fdi-service: stopping");
  }

  // --- DataReaderListener (Fast DDS threads: short, no entity creation) ---
  void on_data_available(DataReader* reader) override {
    fdi::msg::Sample s;
    SampleInfo info;
    std::vector<Event> got;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const int gi = group_index(s.group_id().to_string());
      if (gi < 0) {
        unknown_group_.fetch_add(1);
        std::lock_guard<std::mutex> lock(name_mu_);
        last_unknown_ = s.group_id().to_string();
        continue;
      }
      Event e;
      e.group = gi;
      e.channel = s.channel_id();
      e.epoch = s.epoch();
      e.value = s.value();
      e.timestamp_ns = s.timestamp_ns();
      e.arrival_ns = fd::steady_ns();
      remember(info.instance_handle, info.publication_handle, gi, e.channel);
      got.push_back(e);
    }
    if (got.empty()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      // bounded: if the worker falls this far behind, the oldest samples go (counted)
      const std::size_t room = kMaxQueue > queue_.size() ? kMaxQueue - queue_.size() : 0;
      if (got.size() > room) {
        const std::size_t drop = std::min(queue_.size(), got.size() - room);
        queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(drop));
        overrun_.fetch_add(drop);
      }
      queue_.insert(queue_.end(), got.begin(), got.end());
    }
    cv_.notify_one();
  }

  void on_requested_deadline_missed(DataReader*, const RequestedDeadlineMissedStatus& status) override {
    std::pair<int, int> key;
    {
      std::lock_guard<std::mutex> lock(handle_mu_);
      auto it = instances_.find(status.last_instance_handle);
      if (it == instances_.end()) return;
      key = it->second;
    }
    spdlog::debug("deadline missed: group {} channel_id {} (total {})", key.first, key.second, status.total_count);
    push_lost(key.first, key.second, fdi::reason::deadline_missed);
  }

  void on_liveliness_changed(DataReader*, const LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change <= 0) return;
    std::set<std::pair<int, int>> chans;
    {
      std::lock_guard<std::mutex> lock(handle_mu_);
      auto it = writers_.find(status.last_publication_handle);
      if (it == writers_.end()) return;
      chans = it->second;
    }
    for (const auto& [g, c] : chans) push_lost(g, c, fdi::reason::not_alive);
  }

  void on_requested_incompatible_qos(DataReader*, const RequestedIncompatibleQosStatus& status) override {
    spdlog::error("a sample writer has incompatible QoS (policy id {}): its deadline must be <= {} ms and its "
                  "liveliness lease <= {} ms", status.last_policy_id, cfg_.deadline_ms, cfg_.liveliness_lease_ms);
  }

  void on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& status) override {
    spdlog::info("sample writers matched: {} (change {:+d})", status.current_count, status.current_count_change);
  }

 private:
  struct Group {
    fdi::config::ServiceGroup cfg;
    std::unique_ptr<fdi::GroupMonitor> mon;
    std::int64_t last_health_ns = 0;
    std::uint64_t health_seq = 0;
    std::uint64_t rejected_since_log = 0;
    std::int64_t last_reject_log_ns = 0;
  };

  int group_index(const std::string& id) const {
    for (std::size_t i = 0; i < ids_.size(); ++i)
      if (ids_[i] == id) return static_cast<int>(i);
    return -1;
  }

  std::string last_unknown_id() {
    std::lock_guard<std::mutex> lock(name_mu_);
    return last_unknown_;
  }

  /// Maps instance and writer handles to channels for the deadline/liveliness callbacks. Per
  /// sample this costs one 16-byte compare; the maps are touched only when something is new.
  void remember(const InstanceHandle_t& inst, const InstanceHandle_t& writer, int g, int c) {
    if (c < 0 || c >= kMaxChannels) return;
    Known& k = known_[static_cast<std::size_t>(g) * kMaxChannels + static_cast<std::size_t>(c)];
    if (k.seen && std::memcmp(k.writer.value, writer.value, sizeof(writer.value)) == 0) return;
    k.seen = true;
    k.writer = writer;
    std::lock_guard<std::mutex> lock(handle_mu_);
    if (instances_.size() < 4096) instances_.emplace(inst, std::make_pair(g, c));
    auto& set = writers_[writer];
    if (set.size() < 4096) set.emplace(g, c);
  }

  void push_lost(int g, int c, std::uint32_t why) {
    Event e;
    e.kind = Event::Kind::lost;
    e.group = g;
    e.channel = c;
    e.reason = why;
    e.arrival_ns = fd::steady_ns();
    {
      std::lock_guard<std::mutex> lock(mu_);
      queue_.push_back(e);
    }
    cv_.notify_one();
  }

  void publish_recovered(Group& g, const fdi::RecoveredEstimate& e, fdi::msg::Recovered& m) {
    m.group_id(g.cfg.id);
    m.epoch(e.epoch);
    m.input_epoch(e.input_epoch);
    m.source_timestamp_ns(e.source_timestamp_ns);
    const std::int64_t now = fd::wall_ns();
    m.timestamp_ns(now);
    m.latency_ns(now - e.source_timestamp_ns);
    m.quantity(fd::to_msg(g.cfg.quantity));
    m.estimate({e.estimate(0), e.estimate(1), e.estimate(2)});
    m.channels_used_mask(e.used_mask);
    m.gdop(e.gdop);
    m.state(fd::to_msg(e.state));
    recovered_writer_->write(&m);
  }

  void publish_health(Group& g, const fdi::GroupHealth& h, std::int64_t now) {
    fdi::msg::Health m;
    fd::fill_health(m, g.cfg.id, g.cfg.quantity, h, unknown_group_.load(), ++g.health_seq);
    m.rejected().queue_overrun(overrun_.load());
    health_writer_->write(&m);
    g.last_health_ns = now;
  }

  /// One line per change, against the previously published state (the monitor keeps it).
  void log_changes(Group& g, const fdi::GroupHealth& h) {
    const fdi::PublishedState& was = g.mon->previous_published();
    if (!was.valid) {
      spdlog::info("group {}: {} (waiting for samples)", g.cfg.id, fdi::to_string(h.state));
    } else if (h.state != was.state) {
      if (h.state == fdi::GroupState::fault_detected)
        spdlog::warn("group {}: {} -> {} (statistic {:.3g} > threshold {:.3g} {}, epoch {})", g.cfg.id,
                     fdi::to_string(was.state), fdi::to_string(h.state), h.statistic, h.threshold,
                     fdi::config::unit_of(g.cfg.quantity), h.detection_epoch);
      else
        spdlog::info("group {}: {} -> {} (epoch {})", g.cfg.id, fdi::to_string(was.state), fdi::to_string(h.state), h.last_epoch);
    }
    if (h.isolated_channels.size() != was.isolations && !h.isolated_channels.empty()) {
      const int c = h.isolated_channels.back();
      if (c >= static_cast<int>(g.cfg.group.h.rows()))
        spdlog::warn("group {}: the helper was found faulty; no main isolated", g.cfg.id);
      else
        spdlog::warn("group {}: isolated sensor {} (channel_id {}) by {}, {:.2f} s after detection; estimating with "
                     "the rest (GDOP {:.3f})", g.cfg.id, c + 1, c, h.strategy, h.isolation_delay_s, h.gdop);
      if (h.fault.channel >= 0)
        spdlog::info("group {}: fault estimate: {} in channel_id {} from epoch {}, size {:.4g}, slope {:.4g} per s",
                     g.cfg.id, fdi::to_string(h.fault.kind), h.fault.channel, h.fault.onset_epoch, h.fault.magnitude,
                     h.fault.slope_per_s);
    }
    if (was.valid) {
      for (std::size_t c = 0; c < h.channels.size() && c < was.channels.size(); ++c) {
        if (h.channels[c].state != was.channels[c])
          spdlog::info("group {}: channel_id {} {} -> {} (reasons 0x{:x})", g.cfg.id, c, fdi::to_string(was.channels[c]),
                       fdi::to_string(h.channels[c].state), h.channels[c].reasons);
        else if (c < was.lost_reasons.size() && (h.channels[c].reasons & fdi::reason::lost_bits) != was.lost_reasons[c])
          spdlog::info("group {}: channel_id {} {}, now reasons 0x{:x}", g.cfg.id, c, fdi::to_string(h.channels[c].state),
                       h.channels[c].reasons);
      }
    }
    if (h.strategy_disabled && !h.strategy_error.empty() && (!was.valid || h.state != was.state))
      spdlog::error("group {}: isolation strategy disabled: {}", g.cfg.id, h.strategy_error);
  }

  fdi::config::ServiceConfig cfg_;
  std::vector<Group> groups_;
  std::vector<std::string> ids_;
  DomainParticipant* participant_ = nullptr;
  TypeSupport sample_type_, health_type_, recovered_type_;
  DataReader* reader_ = nullptr;
  DataWriter* health_writer_ = nullptr;
  DataWriter* recovered_writer_ = nullptr;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Event> queue_;
  static constexpr int kMaxChannels = 64;
  struct Known {
    bool seen = false;
    InstanceHandle_t writer;
  };
  std::vector<Known> known_;  // per (group, channel), listener thread only
  std::mutex handle_mu_;
  std::map<InstanceHandle_t, std::pair<int, int>, HandleLess> instances_;
  std::map<InstanceHandle_t, std::set<std::pair<int, int>>, HandleLess> writers_;
  static constexpr std::size_t kMaxQueue = 1 << 18;  // samples between listener and worker
  std::atomic<std::uint64_t> unknown_group_{0};
  std::atomic<std::uint64_t> overrun_{0};
  std::uint64_t overrun_logged_ = 0;
  std::uint64_t unknown_logged_ = 0;
  std::int64_t last_unknown_log_ns_ = 0;
  std::mutex name_mu_;
  std::string last_unknown_;
};

const char* kUsage =
    "usage: fdi-service [--config FILE] [--domain N] [--log-level LEVEL]\n"
    "\n"
    "Subscribes to sensor samples (topic fdi/sample), detects and isolates faulty channels with the\n"
    "isolation plugin each group's config names, and publishes health (fdi/health, on every change\n"
    "and at each heartbeat) and one recovered estimate per epoch (fdi/recovered).\n"
    "\n"
    "  --config FILE      service config (default: configs/service.yaml)\n"
    "  --domain N         DDS domain id 0..232 (default: the config's domain_id, else 0)\n"
    "  --log-level LEVEL  trace, debug, info, warn, error, critical, off (default: the config's)\n"
    "  -h, --help         this text\n"
    "\n"
    "Stops cleanly on SIGINT/SIGTERM. Exit status: 0 ok, 1 runtime failure, 2 bad arguments or config.\n";

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  std::string domain_arg, level_arg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "fdi-service: " << name << " needs a value\n" << kUsage;
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--config") config_path = value("--config");
    else if (a == "--domain") domain_arg = value("--domain");
    else if (a == "--log-level") level_arg = value("--log-level");
    else {
      std::cerr << "fdi-service: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("fdi-service"));  // logs on stderr, like any daemon
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [fdi-service] [%^%l%$] %v");
  fdi::config::ServiceConfig cfg;
  int domain = 0;
  try {
    if (config_path.empty()) config_path = fdi::paths::default_config("service.yaml");
    cfg = fdi::config::load_service(config_path);
    domain = domain_arg.empty() ? cfg.domain_id : fd::parse_domain(domain_arg);
    const std::string level = level_arg.empty() ? cfg.log_level : level_arg;
    const auto lv = spdlog::level::from_str(level);
    if (lv == spdlog::level::off && level != "off") throw std::invalid_argument("--log-level: unknown level '" + level + "'");
    spdlog::set_level(lv);
    fd::load_profiles();
  } catch (const fdi::config::ConfigError& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    ServiceApp app(cfg, domain);
    app.run();
  } catch (const fdi::PluginError& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 1;
  }
  spdlog::info("fdi-service: stopped cleanly");
  return 0;
}
