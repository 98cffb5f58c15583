#include "systemd_notify.hpp"

#include <systemd/sd-daemon.h>

namespace fdi::service {

SystemdNotifier::SystemdNotifier() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) watchdog_period_ns_ = static_cast<std::int64_t>(usec) * 1000 / 2;
}

void SystemdNotifier::ready(const std::string& status) { sd_notify(0, ("READY=1\nSTATUS=" + status).c_str()); }

void SystemdNotifier::status(const std::string& status) { sd_notify(0, ("STATUS=" + status).c_str()); }

void SystemdNotifier::stopping() { sd_notify(0, "STOPPING=1\nSTATUS=stopping"); }

void SystemdNotifier::feed_watchdog(std::int64_t now_ns) {
  if (watchdog_period_ns_ <= 0 || (fed_ && now_ns - last_feed_ns_ < watchdog_period_ns_)) return;
  sd_notify(0, "WATCHDOG=1");
  fed_ = true;
  last_feed_ns_ = now_ns;
}

}  // namespace fdi::service
