#pragma once
// The service's side of systemd's notify protocol (sd_notify): READY=1, STATUS=, STOPPING=1
// and the watchdog's WATCHDOG=1. Without NOTIFY_SOCKET (not started by systemd) all of it is
// a no-op; the watchdog is fed only when systemd enabled it (WATCHDOG_USEC), at half its interval.
#include <cstdint>
#include <string>

namespace fdi::service {

class SystemdNotifier {
 public:
  SystemdNotifier();
  void ready(const std::string& status);
  void status(const std::string& status);
  void stopping();
  /// Called by the worker loop each iteration: sends WATCHDOG=1 when half the interval passed
  /// since the last one, so a worker that hangs stops feeding and systemd restarts the service.
  void feed_watchdog(std::int64_t now_ns);
  bool watchdog_enabled() const { return watchdog_period_ns_ > 0; }
  std::int64_t watchdog_period_ns() const { return watchdog_period_ns_; }

 private:
  std::int64_t watchdog_period_ns_ = 0;  // half WATCHDOG_USEC, 0: no watchdog
  std::int64_t last_feed_ns_ = 0;
  bool fed_ = false;
};

}  // namespace fdi::service
