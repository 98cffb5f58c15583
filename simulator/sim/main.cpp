// fdi-sim: publishes the channels of one or more sensor groups, one fdi/sample per channel or
// one fdi/unit_sample per 3-axis unit per epoch, from a scenario (sensor set, trajectory, fault
// schedule), from a recorded 3-axis IMU log converted to the group's geometry (sec. 4.8), or
// from a multi-unit recording (fdi::recording) whose units are the group's. The app: sim_app.hpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>

#include "fdi/dds/cli.hpp"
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
  cli.add_option("--wait-readers", opt.wait_readers, "start once N sample readers matched (at most 10 s, else exit 1) instead of start_delay_s")
      ->type_name("N")
      ->transform(fd::whole_number(1, 1000, "a whole number of readers >= 1"));
  cli.add_option("--deadline-ms", opt.deadline_ms, "offered DDS deadline (default 100; must be <= the service's deadline_ms)")
      ->type_name("MS")
      ->transform(fd::whole_number(1, 3600000, "a whole number of ms >= 1"));
  cli.add_option("--history-depth", opt.history_depth,
                 "samples the writer keeps per channel for retransmission (default 256; a fleet of many groups wants a few: "
                 "Fast DDS 2.9's writer walks its whole history at each heartbeat)")
      ->type_name("N")
      ->transform(fd::whole_number(1, 100000, "a whole number of samples >= 1"));
  cli.add_flag("--quiet", opt.quiet, "no progress lines");
  fd::add_security_option(cli, opt.security_file);
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  spdlog::set_default_logger(spdlog::stderr_color_mt("fdi-sim"));  // logs on stderr, like any daemon
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [fdi-sim] [%^%l%$] %v");
  fdi::StopSignal signals;
  return fdi::run_main<fdi::config::ConfigError, fdi::recording::RecordingError, fd::SecurityError>("fdi-sim", [&] {
    fdi::config::ScenarioConfig sc;
    std::vector<std::optional<fdi::Recording>> recordings;
    fdi::setup([&] {
      opt.domain = fd::resolve_domain(domain_arg);
      if (opt.scenario.empty()) opt.scenario = fdi::paths::find_config("scenarios/step_fault_demo.yaml");
      sc = fdi::config::load_scenario(opt.scenario);
      if (opt.rate_hz > 0)
        for (const auto& g : sc.groups)
          if (g.recording && std::abs(opt.rate_hz - g.group.sample_rate_hz) > 1e-3 * g.group.sample_rate_hz)
            throw fdi::SetupError("--rate: group " + g.id + " replays a recording on its own grid (" +
                                  fmt::format("{} Hz", g.group.sample_rate_hz) + "); use --fast to play it faster");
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
