// fdi-latejoin-probe: a test tool (built by tests/latejoin/latejoin.cmake, never installed) that
// joins a running service's domain late, again and again, and measures how soon each join gets
// the current fdi/health (docs/wire-contract.md, "Late joiners": the state within 200 ms of matching, every time).
// Each join is a new participant (fdi::dds::Domain) with a health reader from
// Domain::make_health_reader, i.e. the contract's QoS, whatever they are. Per join it prints
//   latejoin-probe: join I matched_ms=M after_match_ms=A after_create_ms=C state=S
// (M: creation to the subscription-matched callback; A: that callback to the first valid health
// sample of the group; C: creation of the participant and reader to that sample), then
//   latejoin-probe: summary joins=N missing=K over_limit=L max_after_match_ms=.. median_after_match_ms=..
//                   max_after_create_ms=.. median_after_create_ms=..
// and exits 0 (the test judges), 1 if a join got nothing within --wait-ms, 2 on usage errors.
// --print-ownership prints the contract health reader's ownership kind (shared|exclusive).
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "fdi/dds/cli.hpp"
#include "fdi/dds/domain.hpp"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace {

void say(const std::string& line) { std::cout << "latejoin-probe: " << line << std::endl; }

/// One join's timestamps (steady clock [ns], 0: not yet), set on Fast DDS's threads.
class Join : public DataReaderListener {
 public:
  explicit Join(std::string group) : group_(std::move(group)) {}
  std::atomic<std::int64_t> matched_ns{0}, first_ns{0};
  std::atomic<int> state{-1};

  void on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& s) override {
    std::int64_t zero = 0;
    if (s.current_count_change > 0) matched_ns.compare_exchange_strong(zero, fd::steady_ns());
  }
  void on_data_available(DataReader* reader) override {
    fdi::msg::Health h;
    SampleInfo info;
    while (reader->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || h.group_id().to_string() != group_) continue;
      std::int64_t zero = 0;
      if (first_ns.compare_exchange_strong(zero, fd::steady_ns())) state.store(static_cast<int>(h.state()));
    }
  }

 private:
  std::string group_;
};

double ms_of(std::int64_t ns) { return static_cast<double>(ns) / 1e6; }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = 0, joins = 20;
  long wait_ms = 5000, pause_ms = 200;
  double limit_ms = 200;
  std::string group = "gyro";
  CLI::App cli{"fdi-latejoin-probe: join a domain late N times, time each join's first fdi/health (a test tool)"};
  CLI::Option* domain_opt = fd::add_domain_option(cli, domain, "DDS domain of the service (required for the joins)");
  cli.add_option("--joins", joins, "number of late joins (default 20)")->transform(fd::whole_number(1, 10000, "a count >= 1"));
  cli.add_option("--group", group, "the group whose health counts (default gyro)");
  cli.add_option("--wait-ms", wait_ms, "give up on a join after this [ms] (default 5000)")->transform(fd::whole_number(1, 600000, "ms"));
  cli.add_option("--pause-ms", pause_ms, "pause between joins [ms] (default 200)")->transform(fd::whole_number(0, 600000, "ms"));
  cli.add_option("--limit-ms", limit_ms, "a join whose after_match_ms exceeds this is counted over_limit (default 200)");
  bool print_ownership = false;
  cli.add_flag("--print-ownership", print_ownership,
               "print the ownership kind of the contract's health reader (shared or exclusive) and exit: what a reader of\n"
               "another implementation must ask for (tests/latejoin/cyclone_latejoin.c)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }

  if (print_ownership) {
    std::cout << (fd::health_reader_qos().ownership().kind == EXCLUSIVE_OWNERSHIP_QOS ? "exclusive" : "shared") << std::endl;
    return 0;
  }
  if (domain_opt->count() == 0) {
    std::cerr << "fdi-latejoin-probe: --domain is required" << std::endl;
    return 2;
  }
  std::vector<double> after_match, after_create;
  int missing = 0, over = 0;
  for (int i = 1; i <= joins; ++i) {
    Join join(group);
    const std::int64_t t0 = fd::steady_ns();
    {
      fd::Domain d(domain, "fdi-latejoin-probe");
      StatusMask mask = StatusMask::data_available();
      mask << StatusMask::subscription_matched();
      d.make_health_reader(&join, mask);
      const std::int64_t give_up = t0 + wait_ms * 1'000'000;
      while (join.first_ns.load() == 0 && fd::steady_ns() < give_up) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      // the listener must not run once `join` is gone: the Domain (and its reader) goes first
    }
    const std::int64_t m = join.matched_ns.load(), f = join.first_ns.load();
    if (f == 0) {
      ++missing;
      say("join " + std::to_string(i) + " got no health within " + std::to_string(wait_ms) + " ms (matched " +
          (m ? std::to_string(ms_of(m - t0)) + " ms after creation)" : "never)"));
      continue;
    }
    const double a = m ? std::max(0.0, ms_of(f - m)) : 0.0, c = ms_of(f - t0);
    after_match.push_back(a);
    after_create.push_back(c);
    if (a > limit_ms) ++over;
    char line[256];
    std::snprintf(line, sizeof line, "join %d matched_ms=%.1f after_match_ms=%.1f after_create_ms=%.1f state=%s", i,
                  m ? ms_of(m - t0) : -1.0, a, c, fd::to_string(static_cast<fdi::msg::GroupState>(join.state.load())));
    say(line);
    std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
  }
  auto mx = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  char line[320];
  std::snprintf(line, sizeof line,
                "summary joins=%d missing=%d over_limit=%d max_after_match_ms=%.1f median_after_match_ms=%.1f "
                "max_after_create_ms=%.1f median_after_create_ms=%.1f",
                joins, missing, over, mx(after_match), median(after_match), mx(after_create), median(after_create));
  say(line);
  return missing ? 1 : 0;
}
