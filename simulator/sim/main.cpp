// fdi-sim: publishes the channels of one or more sensor groups, one fdi/sample per channel or
// one fdi/unit_sample per 3-axis unit per epoch, from a scenario (sensor set, trajectory, fault
// schedule), from a recorded 3-axis IMU log converted to the group's geometry (sec. 4.8), or
// from a multi-unit recording (fdi::recording) whose units are the group's. The app: sim_app.hpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>

#include "fdi/dds/cli.hpp"
#include "fdi/mcap/mcap_reader.hpp"
#include "fdi/paths.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/dds/security_check.hpp"
#include "sim_app.hpp"

namespace fd = fdi::dds;

int main(int argc, char** argv) {
  CLI::App cli(
      "Publishes every group of a scenario, one fdi/sample per channel or one fdi/unit_sample per\n"
      "3-axis unit per epoch: simulated sensors on a trajectory with a fault schedule, a replayed\n"
      "3-axis IMU log (sec. 4.8), or a recording of several 3-axis units (recording: {format, path}).",
      "fdi-sim");
  fdi::cli::conventions(cli);
  fdi::sim::Options opt;
  int domain_arg = -1;
  cli.add_option("--scenario", opt.scenario, "scenario YAML (default: configs/scenarios/step_fault_demo.yaml)")->type_name("FILE");
  fd::add_domain_option(cli, domain_arg);
  cli.add_flag("--fast", opt.fast, "publish as fast as possible instead of in real time");
  cli.add_option("--rate", opt.rate_hz, "epoch rate (default: the groups' sample rate)")->type_name("HZ")->check(fd::positive_number());
  cli.add_option("--duration", opt.duration_s, "stop after S seconds of scenario time (default: the scenario's)")
      ->type_name("S")
      ->check(fd::positive_number());
  cli.add_option("--wait-readers", opt.wait_readers, "start once N sample readers matched (at most 10 s, 30 s with --security; else exit 1) instead of start_delay_s")
      ->type_name("N")
      ->transform(fd::whole_number(1, 1000, "a whole number of readers >= 1"));
  cli.add_option("--wait-timeout", opt.wait_timeout_s, "with --wait-readers: wait at most S s (default 10, 30 with --security)")
      ->type_name("S")
      ->check(fd::positive_number("seconds > 0"));
  cli.add_option("--deadline-ms", opt.deadline_ms, "offered DDS deadline (default 100; must be <= the service's deadline_ms)")
      ->type_name("MS")
      ->transform(fd::whole_number(1, 3600000, "a whole number of ms >= 1"));
  cli.add_option("--history-depth", opt.history_depth,
                 "samples the writer keeps per channel for retransmission (default 256; a fleet of many groups wants a few: "
                 "Fast DDS 2.9's writer walks its whole history at each heartbeat)")
      ->type_name("N")
      ->transform(fd::whole_number(1, 100000, "a whole number of samples >= 1"));
  cli.add_flag("--quiet", opt.quiet, "no progress lines");
  cli.add_option("--ros2-imu", opt.ros2_imu_pattern,
                 "publish each unit of the recordings' groups as a ROS 2 IMU driver does, on this ROS 2 topic\n"
                 "({unit}: the 1-based unit number, {name}: its name; e.g. /imu{unit}/data), instead of fdi/*:\n"
                 "sensor_msgs/msg/Imu on rt/<topic>, no key, header.stamp the sample's time")
      ->type_name("PATTERN");
  std::string ros2_qos = "sensor_data";
  cli.add_option("--ros2-qos", ros2_qos, "with --ros2-imu: sensor_data (default: BEST_EFFORT, KEEP_LAST 5) or default (RELIABLE)")
      ->check(CLI::IsMember({"sensor_data", "default"}));
  cli.add_flag("--unit-clocks", opt.unit_clocks,
               "with --ros2-imu: each unit on its own clock, drawn from the scenario's seed: rate 100 Hz..2 kHz, phase,\n"
               "+-200 ppm drift, +-1 ms stamp jitter, FIFO bursts of 1-16, drops, late and bad samples (docs/ros2.md)");
  std::vector<double> unit_rates;
  cli.add_option("--unit-rates", unit_rates, "with --unit-clocks: the units' rates, log-uniform in [MIN, MAX] Hz")
      ->expected(2)
      ->type_name("MIN MAX");
  CLI::Option* replay = cli.add_option("--replay", opt.replay_path,
                                       "publish the samples of a recording instead of a scenario: fdi/sample and\n"
                                       "fdi/unit_sample of FILE.mcap (fdi-monitor --record FILE --record-samples), epochs and\n"
                                       "values as recorded, at the pace they were received (--fast: as fast as the readers\n"
                                       "take them)")
                           ->type_name("FILE.mcap")
                           ->check(CLI::ExistingFile);
  fd::add_security_option(cli, opt.security_file);
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  spdlog::set_default_logger(spdlog::stderr_color_mt("fdi-sim"));  // logs on stderr, like any daemon
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [fdi-sim] [%^%l%$] %v");
  fdi::StopSignal signals;
  return fdi::run_main<fdi::config::ConfigError, fdi::recording::RecordingError, fd::SecurityError, fdi::mcap::McapError>("fdi-sim", [&] {
    fdi::config::ScenarioConfig sc;
    std::vector<std::optional<fdi::Recording>> recordings;
    fdi::setup([&] {
      opt.domain = fd::resolve_domain(domain_arg);
      if (replay->count() > 0) {  // no scenario: the recording is what goes out
        if (!opt.scenario.empty() || !opt.ros2_imu_pattern.empty() || opt.rate_hz > 0 || opt.duration_s > 0)
          throw fdi::SetupError("--replay publishes a recording as it is: not with --scenario, --ros2-imu, --rate or --duration");
        fdi::mcap::check_is_mcap(opt.replay_path);
        if (!opt.security_file.empty()) opt.security = fdi::config::load_security(opt.security_file);
        fd::load_profiles();
        return;
      }
      if (opt.scenario.empty()) opt.scenario = fdi::paths::find_config("scenarios/step_fault_demo.yaml");
      sc = fdi::config::load_scenario(opt.scenario);
      if (opt.rate_hz > 0)
        for (const auto& g : sc.groups)
          if (g.recording && std::abs(opt.rate_hz - g.group.sample_rate_hz) > 1e-3 * g.group.sample_rate_hz)
            throw fdi::SetupError("--rate: group " + g.id + " replays a recording on its own grid (" +
                                  fmt::format("{} Hz", g.group.sample_rate_hz) + "); use --fast to play it faster");
      opt.ros2_reliable = ros2_qos == "default";
      if (!unit_rates.empty()) {
        if (!(unit_rates[0] > 0 && unit_rates[1] >= unit_rates[0] && unit_rates[1] <= 100000))
          throw fdi::SetupError("--unit-rates: 0 < MIN <= MAX <= 100000 Hz");
        opt.unit_rate_min_hz = unit_rates[0];
        opt.unit_rate_max_hz = unit_rates[1];
      }
      if ((opt.unit_clocks || !unit_rates.empty()) && opt.ros2_imu_pattern.empty())
        throw fdi::SetupError("--unit-clocks and --unit-rates go with --ros2-imu");
      if (!opt.ros2_imu_pattern.empty()) {
        for (const auto& g : sc.groups)
          if (!g.recording)
            throw fdi::SetupError("--ros2-imu publishes recordings of 3-axis units: group " + g.id + " of " + opt.scenario +
                                  " replays none");
      }
      recordings = fdi::sim::load_recordings(sc);
      if (!opt.security_file.empty()) opt.security = fdi::config::load_security(opt.security_file);
      fd::load_profiles();
    });
    fdi::sim::SimApp app(std::move(sc), opt, std::move(recordings));
    signals.attach(app);
    const int rc = app.run();
    signals.detach();
    return rc;
  });
}
