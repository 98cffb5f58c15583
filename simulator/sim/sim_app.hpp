#pragma once
// fdi-sim's Application (the hello_world shape): the constructor makes the participant and the
// sample writers, run() waits for the readers, then publishes the scenario's epochs until the
// end or stop(); the Domain deletes the entities.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdi/dds/domain.hpp"
#include "fdi/dds/stall_clock.hpp"
#include "fdi/simulation/recording.hpp"
#include "scenario_config.hpp"

namespace fdi::sim {

struct Options {
  std::string scenario;
  int domain = 0;           // resolved: --domain, FDI_DOMAIN_ID, 0
  bool fast = false;        // as fast as possible (overrides the scenario's real_time)
  double rate_hz = 0.0;     // overrides the scenario's rate
  double duration_s = 0.0;  // overrides the scenario's duration
  int wait_readers = 0;     // wait until this many sample readers matched (max 10 s, 30 s secured), else exit 1
  double wait_timeout_s = 0.0;  // --wait-timeout: that max instead (0: the default)
  long deadline_ms = 100;   // offered deadline (<= the service's requested one)
  long lease_ms = 1000;     // offered liveliness lease (<= the service's)
  int history_depth = 256;  // samples kept per instance for retransmission
  bool quiet = false;
  std::string security_file;           // --security FILE
  fdi::config::SecurityConfig security; // loaded from it (off when none)
  /// --ros2-imu PATTERN: every unit of the recordings' groups published as a ROS 2 IMU driver
  /// does (sensor_msgs/msg/Imu on rt/<topic>, header.stamp its sample's time), the topic from
  /// PATTERN with {unit} the 1-based unit number and {name} its name; instead of fdi/*.
  std::string ros2_imu_pattern;
  bool ros2_reliable = false;  // --ros2-qos default (else the sensor-data profile)
  bool unit_clocks = false;    // --unit-clocks: each unit on its own clock (RetimeSpec's draws)
  double unit_rate_min_hz = 0.0, unit_rate_max_hz = 0.0;  // --unit-rates MIN MAX (0: RetimeSpec's)
  /// --replay FILE.mcap: the samples of a recording (fdi-monitor --record-samples) instead of a
  /// scenario, at the pace they were received or with --fast as fast as the readers take them.
  std::string replay_path;
};

class GroupSource;

class SimApp : public eprosima::fastdds::dds::DataWriterListener {
 public:
  /// recordings[i]: group i's loaded recording, if it replays one.
  SimApp(fdi::config::ScenarioConfig sc, Options opt, std::vector<std::optional<fdi::Recording>> recordings);
  ~SimApp() override;
  SimApp(const SimApp&) = delete;
  SimApp& operator=(const SimApp&) = delete;

  void on_publication_matched(eprosima::fastdds::dds::DataWriter* w,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;

  /// 0 once the scenario was published (or stop() came); 1 when --wait-readers' readers did not
  /// all match within 10 s (one line on stderr, nothing published).
  int run();
  /// run() with --ros2-imu.
  int run_ros2();
  /// run() with --replay.
  int run_replay();
  /// From any thread or a signal handler.
  void stop() { stop_.store(true); }
  /// How long --wait-readers waits: --wait-timeout, else 10 s, 30 s with DDS Security (the
  /// handshakes of several secured participants on a loaded 2-core machine were seen to take
  /// more than 10 s).
  double wait_limit_s() const { return opt_.wait_timeout_s > 0 ? opt_.wait_timeout_s : opt_.security.enabled() ? 30.0 : 10.0; }

 private:
  static int total_channels(const std::vector<GroupSource>& s);
  /// --wait-readers: until that many readers of each sample topic written matched (at most
  /// wait_limit_s(); false and one line on stderr when they did not), else start_delay_s.
  bool wait_for_sample_readers(double start_delay_s);
  void write(fdi::msg::Sample& m, const std::string& group, int channel, std::uint64_t epoch, fdi::msg::Quantity q, double value,
             std::int64_t timestamp_ns);
  void write_unit(fdi::msg::UnitSample& m, const std::string& group, int unit, std::uint64_t epoch, fdi::msg::Quantity q,
                  const double* xyz, std::int64_t timestamp_ns);

  fdi::config::ScenarioConfig sc_;
  Options opt_;
  std::vector<std::optional<fdi::Recording>> recordings_;
  /// The participant and its writers (again after a stall longer than its lease: rejoin()).
  void join();
  void leave();
  void rejoin(std::int64_t stalled_ns);

  fdi::dds::SampleQos qos_;
  std::unique_ptr<fdi::dds::Domain> domain_;
  fdi::dds::StallClock stall_clock_;
  bool uses_channel_ = false, uses_unit_ = false;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;       // fdi/sample
  eprosima::fastdds::dds::DataWriter* unit_writer_ = nullptr;  // fdi/unit_sample
  std::vector<eprosima::fastdds::dds::DataWriter*> ros2_writers_;  // --ros2-imu: one per topic
  std::vector<std::string> ros2_topics_;                           // their DDS topics
  // per group, per unit (flattened in scenario order): the index of its topic's writer; a gyro
  // group's unit and an accelerometer group's unit on one topic share one (one message each sample)
  std::vector<std::size_t> ros2_writer_of_;
  std::atomic<int> matched_{0}, unit_matched_{0};
  std::atomic<bool> stop_{false};
  std::uint64_t write_failures_ = 0;
};

/// Loads each group's recording, logging what the loader found; RecordingError names the file.
std::vector<std::optional<fdi::Recording>> load_recordings(const fdi::config::ScenarioConfig& sc);

}  // namespace fdi::sim
