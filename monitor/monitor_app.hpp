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

#include <vector>

#include "fdi/dds/domain.hpp"
#include "fdi/dds/stall_clock.hpp"
#include "recorder.hpp"
#include "web_server.hpp"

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
  std::string web_listen;              // --web ADDR:PORT: the live dashboard ("" none)
  std::string record_path;             // --record FILE.mcap ("" none)
  bool record_samples = false;         // --record-samples: fdi/sample and fdi/unit_sample too
};

/// A point of the dashboard's chart: a health's statistic against its threshold.
struct HistoryPoint {
  std::int64_t t_ns = 0;
  double statistic = 0.0;
  double threshold = 0.0;
};
/// A state change or isolation, for the dashboard's log.
struct LogEntry {
  std::int64_t t_ns = 0;
  std::string state;
  std::vector<std::uint16_t> isolated_channels;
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
  // the dashboard's (--web): the last lines as --json prints them, when the health came, who
  // wrote it, the last 60 s of statistic and threshold, the state changes
  std::string health_line, recovered_line, calibration_line;
  std::int64_t health_rx_ns = 0;
  std::int64_t recovered_pushed_ns = 0;  // the last recovered sent to the page (at most 10 per s)
  std::string owner;
  std::deque<HistoryPoint> history;
  std::deque<LogEntry> log;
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
  /// GET /api/status and the WebSocket's first message (docs/dashboard.md): every group's last
  /// health, recovered and calibration, owner, staleness, 60 s of history and its log.
  std::string status_json(const char* type);
  /// The dashboard's share of a received health (mu_ held): history, log, the line.
  void note_for_web(GroupView& v, const fdi::msg::Health& h, bool changed, std::int64_t rx_ns);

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
  std::atomic<eprosima::fastdds::dds::DataReader*> sample_reader_{nullptr};       // --record-samples
  std::atomic<eprosima::fastdds::dds::DataReader*> unit_sample_reader_{nullptr};  // --record-samples
  std::unique_ptr<Recorder> recorder_;  // --record (written under mu_)
  std::unique_ptr<WebServer> web_;      // --web
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::map<std::string, GroupView> groups_;
  std::deque<std::string> lines_, events_;
};

}  // namespace fdi::monitor
