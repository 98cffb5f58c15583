// fdi-bench-dds: end-to-end latency and sustained rate over Fast DDS.
//   fdi-bench-dds relay --domain N [--channels 5]
//       the baseline: a raw two-hop relay with the same wire pattern as the service (it takes
//       the channel samples of an epoch and, once all have arrived, writes one fdi/recovered),
//       but no FDI work, no alignment buffer, no worker thread.
//   fdi-bench-dds drive --domain N --rate HZ --duration S [--group ID] [--channels 5]
//       publishes epochs of C channels at HZ for S seconds and receives fdi/recovered from
//       whichever is running (fdi-service or the relay): prints one line of results. The
//       samples go out from one participant and fdi/recovered comes in on another, as a sensor
//       and a monitor would (their own identities with DDS Security).
//   --security FILE (both): DDS Security with that `security:` file; drive's recovered reader
//       takes --reader-security FILE if given (make-pki.sh has no role that both writes
//       samples and reads recovered: the sensor's and the monitor's identities do it).
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "fdi/dds/cli.hpp"
#include "fdi/dds/domain.hpp"
#include "fdi/config/security_config.hpp"
#include "fdi/dds/security_check.hpp"
#include "fdi/simulation/rng.hpp"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace {

fd::SampleQos bench_sample_qos() {
  fd::SampleQos q;
  q.deadline_ms = 1000;
  q.depth = 256;
  return q;
}

class Relay : public DataReaderListener {
 public:
  Relay(int domain, int channels, const fdi::config::SecurityConfig& security)
      : e_(domain, "fdi-bench-relay", security), channels_(channels) {
    writer_ = e_.make_recovered_writer();
    reader_ = e_.make_sample_reader(bench_sample_qos(), this, StatusMask::data_available());
  }
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;
  ~Relay() override { fdi::dds::Domain::retire({reader_}); }
  void on_data_available(DataReader* r) override {
    fdi::msg::Sample s;
    SampleInfo info;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::string group = s.group_id().to_string();
      auto& slot = pending_[{group, s.epoch()}];
      ++slot.first;
      slot.second = std::max(slot.second, s.timestamp_ns());
      if (slot.first < channels_) continue;
      fdi::msg::Recovered m;
      m.group_id(s.group_id());
      m.epoch(s.epoch());
      m.input_epoch(s.epoch());
      m.source_timestamp_ns(slot.second);
      const auto now = fd::wall_ns();
      m.timestamp_ns(now);
      m.latency_ns(now - slot.second);
      m.estimate({s.value(), s.value(), s.value()});
      writer_->write(&m);
      pending_.erase(pending_.lower_bound({group, 0}), pending_.upper_bound({group, s.epoch()}));  // this group's, up to this epoch
    }
  }
  void run() {
    while (!fdi::StopSignal::requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

 private:
  fd::Domain e_;
  int channels_;
  DataWriter* writer_ = nullptr;
  DataReader* reader_ = nullptr;
  std::map<std::pair<std::string, std::uint64_t>, std::pair<int, std::int64_t>> pending_;  // (group, epoch): a fleet's groups apart
};

class Driver : public DataReaderListener {
 public:
  Driver(int domain, std::string group, const fdi::config::SecurityConfig& writer_security,
         const fdi::config::SecurityConfig& reader_security)
      : e_(domain, "fdi-bench-driver", writer_security),
        r_(domain, "fdi-bench-driver-reader", reader_security),
        group_(std::move(group)) {
    writer_ = e_.make_sample_writer(bench_sample_qos());
    reader_ = r_.make_recovered_reader(this, StatusMask::data_available());
    lat_ns_.reserve(1 << 22);
  }
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;
  ~Driver() override { fdi::dds::Domain::retire({reader_}); }

  void on_data_available(DataReader* r) override {
    fdi::msg::Recovered m;
    SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto now = fd::wall_ns();
      std::lock_guard<std::mutex> lock(mu_);
      if (m.input_epoch() < measure_from_) continue;
      lat_ns_.push_back(now - m.source_timestamp_ns());
      ++received_;
      first_ = std::min(first_, m.input_epoch());
      last_ = std::max(last_, m.input_epoch());
    }
  }

  int run(double rate_hz, double duration_s, int channels) {
    // discovery: wait until the recovered writer and the sample reader matched
    for (int i = 0; i < 1000 && !fdi::StopSignal::requested(); ++i) {
      PublicationMatchedStatus ps;
      SubscriptionMatchedStatus ss;
      writer_->get_publication_matched_status(ps);
      reader_->get_subscription_matched_status(ss);
      if (ps.current_count > 0 && ss.current_count > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto epochs = static_cast<std::uint64_t>(rate_hz * duration_s);
    const std::uint64_t warmup = std::max<std::uint64_t>(50, static_cast<std::uint64_t>(rate_hz * 0.5));  // 0.5 s
    {
      std::lock_guard<std::mutex> lock(mu_);
      measure_from_ = warmup;
    }
    fdi::msg::Sample s;
    s.group_id(group_);
    s.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
    fdi::Rng rng(7);
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t k = 0;
    for (; k < epochs && !fdi::StopSignal::requested(); ++k) {
      std::this_thread::sleep_until(t0 + period * static_cast<std::int64_t>(k));
      for (int c = 0; c < channels; ++c) {
        s.channel_id(static_cast<std::uint16_t>(c));
        s.epoch(k);
        s.value(0.1 + 2.8e-6 * rng.normal());  // the EG-1300's noise: no false alarms at tau 4e-5
        s.timestamp_ns(fd::wall_ns());
        writer_->write(&s);
      }
    }
    const double send_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // drain
    for (int i = 0; i < 300; ++i) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (last_ + 1 >= k && received_ > 0) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<std::int64_t> v = lat_ns_;
    std::sort(v.begin(), v.end());
    auto pct = [&](double p) { return v.empty() ? 0.0 : static_cast<double>(v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]) * 1e-3; };
    const std::uint64_t expected = k > warmup ? k - warmup : 0;
    const std::uint64_t lost = expected > received_ ? expected - received_ : 0;
    std::printf("rate_hz=%.0f channels=%d epochs_sent=%llu send_s=%.2f achieved_hz=%.0f measured=%llu lost=%llu "
                "p50_us=%.1f p90_us=%.1f p99_us=%.1f max_us=%.1f\n",
                rate_hz, channels, static_cast<unsigned long long>(k), send_s, static_cast<double>(k) / send_s,
                static_cast<unsigned long long>(received_), static_cast<unsigned long long>(lost), pct(0.5), pct(0.9),
                pct(0.99), pct(1.0));
    return 0;
  }

 private:
  fd::Domain e_;  // the samples' writer (a sensor)
  fd::Domain r_;  // the recovered reader (a monitor)
  std::string group_;
  DataWriter* writer_ = nullptr;
  DataReader* reader_ = nullptr;
  std::mutex mu_;
  std::vector<std::int64_t> lat_ns_;
  std::uint64_t received_ = 0;
  std::uint64_t first_ = ~0ULL;
  std::uint64_t last_ = 0;
  std::uint64_t measure_from_ = ~0ULL;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("End-to-end latency and sustained rate over Fast DDS (bench/run_dds_bench.sh runs it).", "fdi-bench-dds");
  fdi::cli::conventions(cli);
  cli.require_subcommand(1);
  int domain = -1, channels = 5;
  double rate = 1000, duration = 10;
  std::string group = "bench";
  std::string security_file, reader_security_file;
  CLI::App* relay = cli.add_subcommand(
      "relay",
      "the baseline: a raw two-hop relay with the same wire pattern as the service (it takes the channel samples\n"
      "of an epoch and, once all have arrived, writes one fdi/recovered), but no FDI work");
  CLI::App* drive = cli.add_subcommand(
      "drive",
      "publishes epochs of C channels at HZ for S seconds and receives fdi/recovered from whichever is running\n"
      "(fdi-service or the relay): prints one line of results");
  for (CLI::App* sub : {relay, drive}) {
    fd::add_domain_option(*sub, domain);
    sub->add_option("--channels", channels, "channels per epoch (default 5)")
        ->type_name("C")
        ->transform(fd::whole_number(1, 64, "a whole number of channels from 1 to 64"));
    fd::add_security_option(*sub, security_file);
  }
  drive->add_option("--reader-security", reader_security_file,
                    "DDS Security files of the fdi/recovered reader's participant (default: --security's)")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
  drive->add_option("--rate", rate, "epochs per second (default 1000)")->type_name("HZ")->check(fd::positive_number());
  drive->add_option("--duration", duration, "seconds of sending (default 10)")->type_name("S")->check(fd::positive_number());
  drive->add_option("--group", group, "group id of the samples (default bench)")->type_name("ID");
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  fdi::StopSignal signals;  // SIGINT/SIGTERM: StopSignal::requested() ends the loops
  return fdi::run_main<fdi::config::ConfigError, fd::SecurityError>("fdi-bench-dds", [&] {
    fdi::config::SecurityConfig security, reader_security;
    fdi::setup([&] {
      domain = fd::resolve_domain(domain);
      if (!security_file.empty()) security = fdi::config::load_security(security_file);
      reader_security = reader_security_file.empty() ? security : fdi::config::load_security(reader_security_file);
      fd::load_profiles();
    });
    if (relay->parsed()) {
      Relay r(domain, channels, security);
      r.run();
      return 0;
    }
    Driver d(domain, group, security, reader_security);
    return d.run(rate, duration, channels);
  });
}
