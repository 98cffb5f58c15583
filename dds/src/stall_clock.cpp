#include "fdi/dds/stall_clock.hpp"

namespace fdi::dds {

StallClock::StallClock(std::chrono::milliseconds tick) : tick_(tick), thread_([this] { run(); }) {}

StallClock::~StallClock() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

std::int64_t StallClock::take_stall_ns() { return max_late_ns_.exchange(0); }

void StallClock::run() {
  using clock = std::chrono::steady_clock;
  const auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(clock::now().time_since_epoch()).count();
  };
  const std::int64_t tick_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(tick_).count();
  std::unique_lock<std::mutex> lock(mu_);
  TickGap gap;
  gap.tick(now_ns());
  while (!cv_.wait_for(lock, tick_, [this] { return stop_; })) {
    const std::int64_t late = gap.tick(now_ns()) - tick_ns;
    std::int64_t seen = max_late_ns_.load();
    while (late > seen && !max_late_ns_.compare_exchange_weak(seen, late)) {
    }
  }
}

}  // namespace fdi::dds
