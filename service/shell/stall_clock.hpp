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
#include <thread>

namespace fdi::service {

class StallClock {
 public:
  explicit StallClock(std::chrono::milliseconds tick = std::chrono::milliseconds(50));
  ~StallClock();
  StallClock(const StallClock&) = delete;
  StallClock& operator=(const StallClock&) = delete;

  /// The longest time between two ticks since the last call, beyond the tick itself (ns; 0 if
  /// none was late), and starts counting again.
  std::int64_t take_stall_ns();

 private:
  void run();

  const std::chrono::milliseconds tick_;
  std::atomic<std::int64_t> max_late_ns_{0};
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;  // under mu_
  std::thread thread_;  // last: it starts once the members above exist
};

}  // namespace fdi::service
