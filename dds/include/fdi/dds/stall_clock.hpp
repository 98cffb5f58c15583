#pragma once
// How long this whole process was stopped or starved. A thread that does nothing but tick
// records the largest gap between two of its ticks: a SIGSTOP, a paused VM or a starved machine
// stops every thread (Fast DDS's too, so the peers stop hearing from this participant), while a
// long call on the worker thread (a plugin loading) does not stop the ticks.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace fdi::dds {

/// The one stall rule: how long passed between two consecutive ticks (ns; 0 at the first).
/// StallClock ticks it from a thread of its own (the whole process stopped); the hot standby
/// from the worker loop's passes (the worker stalled).
class TickGap {
 public:
  std::int64_t tick(std::int64_t now_ns) {
    const std::int64_t gap_ns = last_ns_ > 0 ? now_ns - last_ns_ : 0;
    last_ns_ = now_ns;
    return gap_ns;
  }

 private:
  std::int64_t last_ns_ = 0;
};

class StallClock {
 public:
  explicit StallClock(std::chrono::milliseconds tick = std::chrono::milliseconds(50));
  ~StallClock();
  StallClock(const StallClock&) = delete;
  StallClock& operator=(const StallClock&) = delete;

  /// The longest time between two ticks since the last call, beyond the tick itself (ns; 0 if
  /// none was late), and starts counting again.
  std::int64_t take_stall_ns();
  /// take_stall_ns() when it is longer than `lease_ms` (the peers have dropped this participant:
  /// it must join again, docs/wire-contract.md "Leases"), else 0.
  std::int64_t take_stall_past(long lease_ms) {
    const std::int64_t s = take_stall_ns();
    return s > static_cast<std::int64_t>(lease_ms) * 1'000'000 ? s : 0;
  }

 private:
  void run();

  const std::chrono::milliseconds tick_;
  std::atomic<std::int64_t> max_late_ns_{0};
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;  // under mu_
  std::thread thread_;  // last: it starts once the members above exist
};

/// The one log line of a rejoin after such a stall (the service, fdi-sim and fdi-monitor).
inline std::string rejoin_text(std::int64_t stalled_ns, long lease_ms) {
  return "the process did not run for " + std::to_string(stalled_ns / 1'000'000) + " ms, longer than its participant lease (" +
         std::to_string(lease_ms) + " ms): its peers have dropped it; leaving the domain and joining again with a new participant";
}

}  // namespace fdi::dds
