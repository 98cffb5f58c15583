#pragma once
// fdi-monitor's Application (the hello_world shape): the constructor makes the participant and
// the health, recovered and calibration readers, run() prints the table or the JSON lines until
// stop(), --duration or --expect's state, the destructor deletes the readers before the Domain.
#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "fdi/dds/domain.hpp"
#include "fdi/dds/stall_clock.hpp"

namespace fdi::monitor {

struct Options {
  int domain = 0;           // resolved: --domain, FDI_DOMAIN_ID, 0
  bool json = false;
  double duration_s = 0.0;  // 0 = until SIGINT/SIGTERM
  std::string group;        // only this group ("" = all)
  long recovered_every = 1; // --json: print every Nth recovered message per group
  std::string expect;       // --expect STATE: a GroupState name, "" = none
  std::string security_file;           // --security FILE
  bool exclusive = false;              // --ownership exclusive: the services' output_ownership
  fdi::config::SecurityConfig security; // loaded from it (off when none)
};

/// What the monitor last received of one group.
struct GroupView {
  fdi::msg::Health health;
  bool has_health = false;
  fdi::msg::Recovered rec;
  bool has_rec = false;
  long rec_count = 0;
  long rec_count_at_last_draw = 0;
  std::int64_t last_e2e_ns = 0;
  fdi::msg::Calibration calibration;
  bool has_calibration = false;
};

class MonitorApp : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit MonitorApp(Options opt);
  ~MonitorApp() override;
  MonitorApp(const MonitorApp&) = delete;
  MonitorApp& operator=(const MonitorApp&) = delete;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  /// Until stop() or --duration; with --expect, until every group seen is in that state. The
  /// exit status: 0; 1 when --duration passed without a health message, or --expect's state was
  /// not reached (each with one line on stderr).
  int run();
  /// From any thread or a signal handler.
  void stop() { stop_.store(true); }

 private:
  bool wanted(const std::string& g) const { return opt_.group.empty() || g == opt_.group; }
  /// --expect: at least one group's health came, and every group's (the --group one's) last
  /// health is in the expected state. mu_ held.
  bool expectation_met_locked() const;
  /// "gyro ISOLATED, accel NOMINAL": each group's last health state.
  std::string states_seen();
  bool any_health();
  void draw(bool tty, double period_s);

  /// The participant and its readers (again after a stall longer than its lease: rejoin()).
  void join();
  void leave();
  void rejoin(std::int64_t stalled_ns);

  Options opt_;
  std::unique_ptr<fdi::dds::Domain> domain_;  // replaced under mu_ (on_data_available reads it under mu_)
  fdi::dds::StallClock stall_clock_;
  // atomic: the first readers' callbacks compare against the later ones while the constructor
  // still makes them (TSan: on_data_available read calibration_reader_ as it was written)
  std::atomic<eprosima::fastdds::dds::DataReader*> health_reader_{nullptr};
  std::atomic<eprosima::fastdds::dds::DataReader*> rec_reader_{nullptr};
  std::atomic<eprosima::fastdds::dds::DataReader*> calibration_reader_{nullptr};
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::map<std::string, GroupView> groups_;
  std::deque<std::string> lines_, events_;
};

}  // namespace fdi::monitor
