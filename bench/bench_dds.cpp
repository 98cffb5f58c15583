// fdi-bench-dds: end-to-end latency and sustained rate over Fast DDS.
//   fdi-bench-dds relay --domain N [--channels 5]
//       the baseline: a raw two-hop relay with the same wire pattern as the service (it takes
//       the channel samples of an epoch and, once all have arrived, writes one fdi/recovered),
//       but no FDI work, no alignment buffer, no worker thread.
//   fdi-bench-dds drive --domain N --rate HZ --duration S [--group ID] [--channels 5]
//       publishes epochs of C channels at HZ for S seconds and receives fdi/recovered from
//       whichever is running (fdi-service or the relay): prints one line of results.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "dds_common.hpp"
#include "fdi/simulation/rng.hpp"
#include "fdiPubSubTypes.h"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct Entities {
  DomainParticipant* p = nullptr;
  TypeSupport st, rt;
  Topic* ts = nullptr;
  Topic* tr = nullptr;
  Publisher* pub = nullptr;
  Subscriber* sub = nullptr;
  explicit Entities(int domain, const char* name) {
    p = fd::create_participant(domain, name);
    st = TypeSupport(new fdi::msg::SamplePubSubType());
    rt = TypeSupport(new fdi::msg::RecoveredPubSubType());
    st.register_type(p);
    rt.register_type(p);
    ts = p->create_topic(fd::kSampleTopic, st.get_type_name(), TOPIC_QOS_DEFAULT);
    tr = p->create_topic(fd::kRecoveredTopic, rt.get_type_name(), TOPIC_QOS_DEFAULT);
    pub = p->create_publisher(PUBLISHER_QOS_DEFAULT);
    sub = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
    if (!ts || !tr || !pub || !sub) throw std::runtime_error("cannot create DDS entities");
  }
  ~Entities() { fd::destroy_participant(p); }
};

fd::SampleQos bench_sample_qos() {
  fd::SampleQos q;
  q.deadline_ms = 1000;
  q.depth = 256;
  return q;
}

class Relay : public DataReaderListener {
 public:
  Relay(int domain, int channels) : e_(domain, "fdi-bench-relay"), channels_(channels) {
    writer_ = e_.pub->create_datawriter(e_.tr, fd::recovered_writer_qos());
    reader_ = e_.sub->create_datareader(e_.ts, fd::sample_reader_qos(bench_sample_qos()), this, StatusMask::data_available());
    if (!writer_ || !reader_) throw std::runtime_error("cannot create the relay's reader/writer");
  }
  ~Relay() override { reader_->set_listener(nullptr); }
  void on_data_available(DataReader* r) override {
    fdi::msg::Sample s;
    SampleInfo info;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      auto& slot = pending_[s.epoch()];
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
      pending_.erase(pending_.begin(), pending_.upper_bound(s.epoch()));
    }
  }
  void run() {
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

 private:
  Entities e_;
  int channels_;
  DataWriter* writer_ = nullptr;
  DataReader* reader_ = nullptr;
  std::map<std::uint64_t, std::pair<int, std::int64_t>> pending_;
};

class Driver : public DataReaderListener {
 public:
  Driver(int domain, std::string group) : e_(domain, "fdi-bench-driver"), group_(std::move(group)) {
    writer_ = e_.pub->create_datawriter(e_.ts, fd::sample_writer_qos(bench_sample_qos()));
    reader_ = e_.sub->create_datareader(e_.tr, fd::recovered_reader_qos(), this, StatusMask::data_available());
    if (!writer_ || !reader_) throw std::runtime_error("cannot create the driver's reader/writer");
    lat_ns_.reserve(1 << 22);
  }
  ~Driver() override { reader_->set_listener(nullptr); }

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
    for (int i = 0; i < 1000 && !g_stop.load(); ++i) {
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
    for (; k < epochs && !g_stop.load(); ++k) {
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
  Entities e_;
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

const char* kUsage =
    "usage: fdi-bench-dds relay --domain N [--channels C]\n"
    "       fdi-bench-dds drive --domain N --rate HZ --duration S [--group ID] [--channels C]\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string mode = argv[1];
  int domain = 0, channels = 5;
  double rate = 1000, duration = 10;
  std::string group = "bench";
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      const std::string v = argv[++i];
      if (a == "--domain") domain = fd::parse_domain(v);
      else if (a == "--rate") rate = fd::parse_positive(a, v);
      else if (a == "--duration") duration = fd::parse_positive(a, v);
      else if (a == "--channels") channels = std::stoi(v);
      else if (a == "--group") group = v;
      else throw std::invalid_argument("unknown argument '" + a + "'");
    }
    if (!(rate > 0) || !(duration > 0) || channels < 1 || channels > 64) throw std::invalid_argument("rate, duration > 0; 1..64 channels");
  } catch (const std::exception& e) {
    std::cerr << "fdi-bench-dds: " << e.what() << "\n" << kUsage;
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (mode == "relay") {
      Relay r(domain, channels);
      r.run();
      return 0;
    }
    if (mode == "drive") {
      Driver d(domain, group);
      return d.run(rate, duration, channels);
    }
  } catch (const std::exception& e) {
    std::cerr << "fdi-bench-dds: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "fdi-bench-dds: unknown mode '" << mode << "'\n" << kUsage;
  return 2;
}
