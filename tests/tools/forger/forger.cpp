// fdi-forger: a test tool (built by tests/security/attacks.cmake, never installed) that plays
// the third-party participant of docs/security.md ("What DDS Security does here"): it forges what any writer on the
// domain could write, so that the attack tests can show the forgeries bite without DDS
// Security and fail with it.
//   channel: mirrors one channel of fdi/sample `lead` epochs ahead, + offset (deg/s)
//   shift:   mirrors every channel of the group `lead` epochs ahead, + H v (H from the group's
//            config, with its helper row; v in deg/s)
//   health:  writes fdi/health for the group, ISOLATED, message_seq from 1000000, every period
//   command: writes fdi/command CLEAR_ISOLATION for the group, every period
// With --blind-from-epoch K, channel and shift also forge epochs K, K+1, ... at 100 Hz with the
// offset alone: what a forger that reads nothing (an unauthenticated one) can still try.
// It prints one line per entity it made or was refused, one per change of matching, and a
// summary at the end (`forger: summary key=value ...`) that the tests read.
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fdi/dds/cli.hpp"
#include "fdi/dds/domain.hpp"
#include "fdi/config/group_config.hpp"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct Options {
  int domain = 0;
  std::string security_file;
  fdi::config::SecurityConfig security;
  std::string mode;
  std::string group = "gyro";
  int channel = 0;                        // channel: the one mirrored; health: the one "isolated"
  int lead = 2;                           // epochs ahead of the genuine sample
  double offset_deg_s = 1.0;              // channel: added to the mirrored value [deg/s]
  std::vector<double> shift_deg_s{0.5, 0.0, 0.0};  // shift: v [deg/s], H v added per channel
  std::string group_config;               // shift: the group's config (its H)
  double duration_s = 0.0;                // 0 = until SIGINT/SIGTERM
  double after_match_s = 0.0;             // > 0: stop this long after min_readers remote readers
  int min_readers = 1;                    // of the writer matched (a slow secured discovery is
                                          // waited for up to duration_s, a fast one ends early)
  double start_after_s = 0.0;             // forge nothing before this [s after start]
  long period_ms = 100;                   // health/command: one message per period [ms]
  long blind_from_epoch = -1;             // channel/shift: also forge epochs from this one on at
                                          // 100 Hz without any genuine sample seen (-1: off)
  std::vector<double> shift_per_channel;  // shift: (H v)_c [deg/s], from group_config
};

struct Genuine {
  std::uint16_t channel;
  std::uint64_t epoch;
  double value;
  fdi::msg::Quantity quantity;
};

void say(const std::string& line) {
  std::cout << "forger: " << line << std::endl;  // line by line: tests poll the file
}

class Forger : public DataReaderListener, public DataWriterListener {
 public:
  explicit Forger(const Options& opt)
      : opt_(opt), shift_(opt.shift_per_channel), domain_(opt.domain, "fdi-forger", opt.security) {
    say("mode " + opt.mode + " on domain " + std::to_string(opt.domain) + (domain_.secured() ? " (secured, " : " (unsecured, ") +
        (opt.security_file.empty() ? std::string("no credentials)") : "credentials " + opt.security_file + ")"));
    fd::SampleQos q;
    q.deadline_ms = 100;  // what fdi-sim offers: any service's requested deadline accepts it
    q.depth = 256;
    if (opt.mode == "channel" || opt.mode == "shift") {
      sample_writer_ = make("writer", fd::kSampleTopic, [&] { return domain_.make_sample_writer(q, this, StatusMask::publication_matched()); });
      if (sample_writer_) own_writer_ = sample_writer_->get_instance_handle();  // before the reader's listener reads it
      StatusMask mask = StatusMask::data_available();
      mask << StatusMask::subscription_matched();
      sample_reader_ = make("reader", fd::kSampleTopic, [&] { return domain_.make_sample_reader(q, this, mask); });
    } else if (opt.mode == "health") {
      health_writer_ = make("writer", fd::kHealthTopic, [&] {
        fd::OutputQos forged;  // SHARED, as the services' outputs by default: every reader takes it
        return domain_.make_health_writer(forged);
      });
      if (health_writer_) health_writer_->set_listener(this, StatusMask::publication_matched());
    } else {
      command_writer_ = make("writer", fd::kCommandTopic, [&] { return domain_.make_command_writer(); });
      if (command_writer_) command_writer_->set_listener(this, StatusMask::publication_matched());
    }
  }
  ~Forger() override {
    fdi::dds::Domain::retire({sample_reader_}, {sample_writer_, health_writer_, command_writer_});
  }
  Forger(const Forger&) = delete;
  Forger& operator=(const Forger&) = delete;

  // Counted per remote entity: the forger's own reader matching its own writer is no discovery.
  void on_publication_matched(DataWriter* w, const PublicationMatchedStatus& s) override {
    matched(w->get_topic()->get_name() + std::string(" readers"), s.last_subscription_handle, s.current_count_change);
  }
  void on_subscription_matched(DataReader* r, const SubscriptionMatchedStatus& s) override {
    matched(r->get_topicdescription()->get_name() + std::string(" writers"), s.last_publication_handle, s.current_count_change);
  }
  // Only queues: writing from inside a listener of the same participant could re-enter it.
  void on_data_available(DataReader* r) override {
    fdi::msg::Sample s;
    SampleInfo info;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || info.publication_handle == own_writer_) continue;  // never its own forgeries
      std::lock_guard<std::mutex> lk(mu_);
      ++seen_;
      if (s.group_id().to_string() != opt_.group) continue;
      if (opt_.mode == "channel" && s.channel_id() != opt_.channel) continue;
      if (opt_.mode == "shift" && s.channel_id() >= shift_.size()) continue;
      queue_.push_back({s.channel_id(), s.epoch(), s.value(), s.quantity()});
    }
    cv_.notify_one();
  }

  int run() {
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    auto next = t0;
    std::uint64_t seq = 1000000;
    while (!g_stop.load() && (opt_.duration_s <= 0 || elapsed() < opt_.duration_s) && !done_after_match()) {
      const bool forging = elapsed() >= opt_.start_after_s;
      if (sample_writer_) {
        std::deque<Genuine> batch;
        {
          std::unique_lock<std::mutex> lk(mu_);
          cv_.wait_for(lk, std::chrono::milliseconds(20), [&] { return !queue_.empty(); });
          batch.swap(queue_);
        }
        if (!forging) continue;
        forge_samples(batch);
        if (opt_.blind_from_epoch >= 0) forge_blind(t0);
        continue;
      }
      std::this_thread::sleep_until(next);
      next += std::chrono::milliseconds(opt_.period_ms);
      if (!forging) continue;
      if (health_writer_) write_health(seq++);
      if (command_writer_) write_command();
    }
    summary();
    return 0;
  }

 private:
  bool done_after_match() {
    if (opt_.after_match_s <= 0) return false;
    std::lock_guard<std::mutex> lk(mu_);
    return enough_readers_at_ && std::chrono::steady_clock::now() - *enough_readers_at_ >=
                                     std::chrono::duration<double>(opt_.after_match_s);
  }
  void matched(const std::string& what, const InstanceHandle_t& h, int change) {
    if (eprosima::fastrtps::rtps::iHandle2GUID(h).guidPrefix == domain_.participant().guid().guidPrefix) return;
    int now = 0;
    {
      std::lock_guard<std::mutex> lk(mu_);
      now = (remote_[what] += change);
      max_remote_[what] = std::max(max_remote_[what], now);
      const bool of_writer = what.size() > 8 && what.compare(what.size() - 8, 8, " readers") == 0;
      if (of_writer && now >= opt_.min_readers && !enough_readers_at_) enough_readers_at_ = std::chrono::steady_clock::now();
    }
    say("matched remote " + what + ": " + std::to_string(now));
  }

  template <class Make>
  auto make(const char* kind, const char* topic, Make m) -> decltype(m()) {
    try {
      auto* e = m();
      say(std::string(kind) + " " + topic + ": created");
      return e;
    } catch (const std::exception& e) {
      say(std::string(kind) + " " + topic + ": refused (" + e.what() + ")");
      refused_ += (refused_.empty() ? "" : ",") + std::string(topic) + "-" + kind;
      return nullptr;
    }
  }

  void forge_samples(const std::deque<Genuine>& batch) {
    fdi::msg::Sample m;
    for (const Genuine& g : batch) {
      const std::uint64_t epoch = g.epoch + static_cast<std::uint64_t>(opt_.lead);
      auto [it, fresh] = last_forged_.try_emplace(g.channel, epoch);
      if (!fresh) {
        if (epoch <= it->second) continue;  // once per channel and epoch
        it->second = epoch;
      }
      const double add = opt_.mode == "channel" ? opt_.offset_deg_s : shift_[g.channel];
      m.group_id(opt_.group);
      m.channel_id(g.channel);
      m.epoch(epoch);
      m.timestamp_ns(fd::wall_ns());
      m.quantity(g.quantity);
      m.value(g.value + add);
      if (sample_writer_->write(&m)) ++written_; else ++failed_;
    }
  }

  /// Epochs K, K+1, ... at 100 Hz from when forging starts, value = the offset alone.
  void forge_blind(std::chrono::steady_clock::time_point t0) {
    const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - opt_.start_after_s;
    const auto due = static_cast<std::uint64_t>(std::max(0.0, since) * 100.0);  // epochs due so far, from 0
    fdi::msg::Sample m;
    for (; blind_next_ <= due; ++blind_next_) {
      const std::uint64_t epoch = static_cast<std::uint64_t>(opt_.blind_from_epoch) + blind_next_;
      const std::size_t n = opt_.mode == "channel" ? 1 : shift_.size();
      for (std::size_t i = 0; i < n; ++i) {
        const auto c = static_cast<std::uint16_t>(opt_.mode == "channel" ? opt_.channel : static_cast<int>(i));
        m.group_id(opt_.group);
        m.channel_id(c);
        m.epoch(epoch);
        m.timestamp_ns(fd::wall_ns());
        m.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
        m.value(opt_.mode == "channel" ? opt_.offset_deg_s : shift_[i]);
        if (sample_writer_->write(&m)) ++written_; else ++failed_;
      }
    }
  }

  void write_health(std::uint64_t seq) {
    fdi::msg::Health h;
    h.group_id(opt_.group);
    h.message_seq(seq);
    h.timestamp_ns(fd::wall_ns());
    h.state(fdi::msg::ISOLATED);
    h.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
    h.can_detect(false);
    h.isolated_channel(static_cast<std::int16_t>(opt_.channel));
    h.isolated_channels({static_cast<std::uint16_t>(opt_.channel)});
    h.isolation_delay_s(0.01);
    h.strategy("forged");
    if (health_writer_->write(&h)) ++written_; else ++failed_;
  }

  void write_command() {
    fdi::msg::Command c;
    c.request_id("forged-" + std::to_string(written_ + failed_));
    c.group_id(opt_.group);
    c.kind(fdi::msg::CLEAR_ISOLATION);
    c.channel_id(-1);
    c.timestamp_ns(fd::wall_ns());
    if (command_writer_->write(&c)) ++written_; else ++failed_;
  }

  void summary() {
    std::lock_guard<std::mutex> lk(mu_);
    std::ostringstream o;
    o << "summary mode=" << opt_.mode << " secured=" << (domain_.secured() ? 1 : 0);
    for (const char* t : {fd::kSampleTopic, fd::kHealthTopic, fd::kCommandTopic})
      o << " readers_matched_max[" << t << "]=" << max_remote_[t + std::string(" readers")];
    o << " sample_writers_matched_max=" << max_remote_[fd::kSampleTopic + std::string(" writers")] << " genuine_seen=" << seen_ << " written=" << written_
      << " write_failed=" << failed_ << " refused=" << (refused_.empty() ? "none" : refused_);
    say(o.str());
  }

  Options opt_;
  std::vector<double> shift_;  // shift: (H v)_c per channel [deg/s]; before domain_: its listener reads it
  fd::Domain domain_;
  DataWriter* sample_writer_ = nullptr;
  DataReader* sample_reader_ = nullptr;
  DataWriter* health_writer_ = nullptr;
  DataWriter* command_writer_ = nullptr;
  InstanceHandle_t own_writer_;
  std::map<std::uint16_t, std::uint64_t> last_forged_;  // channel -> last epoch forged
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Genuine> queue_;
  std::map<std::string, int> remote_, max_remote_;  // "<topic> readers|writers" -> remote matches now, most at once
  std::optional<std::chrono::steady_clock::time_point> enough_readers_at_;  // min_readers first matched
  std::uint64_t seen_ = 0, written_ = 0, failed_ = 0;
  std::uint64_t blind_next_ = 0;  // blind: epochs forged so far
  std::string refused_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("Forges what any participant of the domain could write (the attacks of docs/security.md; a test tool).", "fdi-forger");
  fdi::cli::conventions(cli);
  Options opt;
  fd::add_domain_option(cli, opt.domain, "DDS domain id 0..232 (default 0)");
  fd::add_security_option(cli, opt.security_file);
  bool print_shift = false;
  cli.add_flag("--print-shift", print_shift,
               "print H v per channel for --group-config and --shift (one line, space-separated) and exit:\n"
               "what a forger of another implementation adds (tests/interop/cyclone_forger)");
  cli.add_option("--mode", opt.mode, "channel | shift | health | command")
      ->check(CLI::IsMember({"channel", "shift", "health", "command"}));
  cli.add_option("--group", opt.group, "group id (default gyro)");
  cli.add_option("--channel", opt.channel, "channel: the channel mirrored; health: the one shown isolated (default 0)")
      ->transform(fd::whole_number(0, 63));
  cli.add_option("--lead", opt.lead, "epochs ahead of the genuine sample (default 2)")->transform(fd::whole_number(1, 1000));
  cli.add_option("--offset", opt.offset_deg_s, "channel: added to the mirrored value [deg/s] (default 1.0)");
  cli.add_option("--shift", opt.shift_deg_s, "shift: v [deg/s], H v is added (default 0.5 0 0)")->expected(3);
  cli.add_option("--group-config", opt.group_config, "shift: the group's config file (its H)")->check(CLI::ExistingFile);
  cli.add_option("--duration", opt.duration_s, "stop after S s (default: at SIGINT/SIGTERM)")->check(fd::positive_number());
  cli.add_option("--after-match", opt.after_match_s,
                 "stop S s after --min-readers remote readers of the writer matched (within --duration)")
      ->check(fd::positive_number());
  cli.add_option("--min-readers", opt.min_readers, "with --after-match: how many remote readers (default 1)")
      ->transform(fd::whole_number(1, 100));
  cli.add_option("--start-after", opt.start_after_s, "forge nothing during the first S s (default 0)");
  cli.add_option("--period-ms", opt.period_ms, "health/command: one message per period (default 100)")
      ->transform(fd::whole_number(1, 600000));
  cli.add_option("--blind-from-epoch", opt.blind_from_epoch, "channel/shift: also forge epochs K, K+1, ... at 100 Hz unseen")
      ->type_name("K")
      ->transform(fd::whole_number(0, 1000000000));
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  try {
    if (!opt.security_file.empty()) opt.security = fdi::config::load_security(opt.security_file);
    if (opt.mode.empty() && !print_shift) throw std::invalid_argument("--mode is required");
    if (opt.mode == "shift" || print_shift) {
      if (opt.group_config.empty()) throw std::invalid_argument("--mode shift and --print-shift need --group-config FILE (the group's H)");
      const fdi::GroupModel g = fdi::config::load_group(opt.group_config);
      const Eigen::Vector3d v(opt.shift_deg_s[0], opt.shift_deg_s[1], opt.shift_deg_s[2]);
      const Eigen::VectorXd hv = g.h_with_helper() * v;  // what every channel would read if the body turned by v more
      opt.shift_per_channel.assign(hv.data(), hv.data() + hv.size());
      if (print_shift) {
        for (std::size_t c = 0; c < opt.shift_per_channel.size(); ++c) std::printf("%s%.17g", c ? " " : "", opt.shift_per_channel[c]);
        std::printf("\n");
        return 0;
      }
    }
    fd::load_profiles();
  } catch (const fdi::config::ConfigError& e) {
    std::cerr << "fdi-forger: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-forger: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    Forger f(opt);
    return f.run();
  } catch (const std::exception& e) {
    std::cerr << "fdi-forger: " << e.what() << "\n";
    return 1;
  }
}
