#pragma once
// The ingest's transport-neutral parts (no DDS here, so the unit tests drive them alone): the
// bounded queue from the listener threads to the worker, and the rule that tells a true loss
// report from a false one.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "fdi/model/hardware_signature.hpp"
#include "fdi/service/engine.hpp"

namespace fdi::service {

/// Events from the transport's threads to the worker. Bounded: if the worker falls this far
/// behind, the oldest events go, counted as overrun.
class EventQueue {
 public:
  explicit EventQueue(std::size_t capacity) : capacity_(capacity) {}

  void push(const std::vector<Event>& got) {
    if (got.empty()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      const std::size_t room = capacity_ > queue_.size() ? capacity_ - queue_.size() : 0;
      if (got.size() > room) {
        const std::size_t drop = std::min(queue_.size(), got.size() - room);
        queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(drop));
        overrun_.fetch_add(drop);
      }
      queue_.insert(queue_.end(), got.begin(), got.end());
    }
    cv_.notify_one();
  }
  void push(const Event& e) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      queue_.push_back(e);  // loss news is rare and never dropped
    }
    cv_.notify_one();
  }
  /// Moves every queued event into out (replacing its contents), waiting up to `wait` for one.
  void drain(std::vector<Event>& out, std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, wait, [&] { return !queue_.empty(); });
    out.assign(queue_.begin(), queue_.end());
    queue_.clear();
  }
  std::uint64_t overrun() const { return overrun_.load(); }

 private:
  std::size_t capacity_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Event> queue_;
  std::atomic<std::uint64_t> overrun_{0};
};

/// The events of one 3-axis sample (fdi/unit_sample) of group `group`: one sample event per
/// axis on channel first + axis, so that each value meets the same checks as a per-channel
/// sample. A unit id the group does not have gives one sample event on channel -1, which the
/// group counts as unknown_channel (one per message, as for a per-channel sample).
inline void append_unit_events(int group, const UnitLayout& units, int unit_id, std::uint64_t epoch,
                               const std::array<double, 3>& value, std::int64_t timestamp_ns, std::int64_t arrival_ns,
                               std::vector<Event>& out) {
  Event e;
  e.group = group;
  e.epoch = epoch;
  e.timestamp_ns = timestamp_ns;
  e.arrival_ns = arrival_ns;
  if (unit_id < 0 || static_cast<std::size_t>(unit_id) >= units.size()) {
    e.value = value[0];
    out.push_back(e);  // channel -1
    return;
  }
  for (int a = 0; a < 3; ++a) {
    e.channel = units[static_cast<std::size_t>(unit_id)] + a;
    e.value = value[static_cast<std::size_t>(a)];
    out.push_back(e);
  }
}

/// Whether a transport's loss report can be true. A deadline miss (reason::lost_timeout) for a
/// channel heard from within half the deadline cannot be: Fast DDS 2.9 reports other instances
/// of a keyed topic once one of them misses its deadline.
inline bool believable_loss(std::uint32_t why, bool heard, std::int64_t last_arrival_ns, std::int64_t now_ns,
                            std::int64_t deadline_ns) {
  return !(why == reason::lost_timeout && heard && now_ns - last_arrival_ns < deadline_ns / 2);
}

}  // namespace fdi::service
