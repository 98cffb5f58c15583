// fdi-monitor: subscribes to fdi/health, fdi/recovered and fdi/calibration and shows a live
// table per group, or (--json) prints one JSON object per received message, for scripts
// (json_output.hpp); --expect STATE makes it a scripted health check. The app: monitor_app.hpp.
#include <iostream>

#include "fdi/dds/cli.hpp"
#include "monitor_app.hpp"
#include "web_server.hpp"
#include "fdi/dds/security_check.hpp"

namespace fd = fdi::dds;

int main(int argc, char** argv) {
  CLI::App cli(
      "Subscribes to fdi/health, fdi/recovered and fdi/calibration and shows a live table per group\n"
      "(sensor numbers are 1-based: sensor = channel_id + 1). A late joiner gets each group's current\n"
      "health and calibration at once.",
      "fdi-monitor");
  fdi::cli::conventions(cli);
  cli.footer("Exit status: 0 ok (--expect: the state was reached), 1 --duration passed without a health message,\n"
             "or --expect's state not reached within --duration, or a runtime failure; 2 bad arguments or configuration.");
  fdi::monitor::Options opt;
  int domain_arg = -1;
  fd::add_domain_option(cli, domain_arg);
  cli.add_flag("--json", opt.json, "one JSON object per received message, one per line, instead of the table\n"
                                   "(schema 1: docs/service.md, \"The monitor's JSON\")");
  CLI::Option* duration = cli.add_option("--duration", opt.duration_s,
                                         "exit after S seconds (default: run until SIGINT/SIGTERM; with --expect, 10);\n"
                                         "exit 1 if no health message came by then")
                              ->type_name("S")
                              ->check(fd::positive_number("seconds > 0"));
  cli.add_option("--group", opt.group, "only this group")->type_name("ID");
  cli.add_option("--expect", opt.expect,
                 "exit 0 as soon as every group seen (at least one; with --group, that one) is in STATE\n"
                 "(its last health's state), else 1 at the end of --duration")
      ->type_name("STATE")
      ->check(CLI::IsMember({"NOMINAL", "FAULT_DETECTED", "ISOLATED", "DEGRADED", "STALE"}));
  cli.add_option("--recovered-every", opt.recovered_every, "with --json, print every Nth recovered message of a group (default 1)")
      ->type_name("N")
      ->transform(fd::whole_number(1, 1000000000, "a whole number >= 1"));
  std::string ownership = "shared";
  cli.add_option("--ownership", ownership,
                 "the services' output_ownership: shared (default) or exclusive (readers must ask for\n"
                 "EXCLUSIVE ownership to match an exclusive deployment's outputs)")
      ->check(CLI::IsMember({"shared", "exclusive"}));
  cli.add_option("--web", opt.web_listen,
                 "serve the live dashboard on ADDR:PORT (IPv4; port 0: any free one; 0.0.0.0: every\n"
                 "interface): http://ADDR:PORT/, GET /api/status, WebSocket /ws; its URL goes to stderr\n"
                 "(docs/dashboard.md)")
      ->type_name("ADDR:PORT")
      ->check(CLI::Validator([](std::string& v) { return fdi::monitor::listen_problem(v); }, "ADDR:PORT"));
  CLI::Option* record = cli.add_option("--record", opt.record_path,
                                       "record everything received to FILE.mcap (MCAP: Foxglove Studio, PlotJuggler and the\n"
                                       "ROS 2 tools open it; closed cleanly on SIGINT/SIGTERM, readable up to its last whole\n"
                                       "chunk after a SIGKILL; docs/dashboard.md)")
                            ->type_name("FILE.mcap");
  cli.add_flag("--record-samples", opt.record_samples, "with --record, also the inputs: fdi/sample and fdi/unit_sample")->needs(record);
  fd::add_security_option(cli, opt.security_file);
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  if (!opt.expect.empty() && duration->count() == 0) opt.duration_s = 10.0;
  opt.exclusive = ownership == "exclusive";
  fdi::StopSignal signals;
  return fdi::run_main<fdi::config::ConfigError, fd::SecurityError>("fdi-monitor", [&] {
    fdi::setup([&] {
      opt.domain = fd::resolve_domain(domain_arg);
      if (!opt.security_file.empty()) opt.security = fdi::config::load_security(opt.security_file);
      fd::load_profiles();
    });
    fdi::monitor::MonitorApp app(opt);
    signals.attach(app);
    const int rc = app.run();
    signals.detach();
    return rc;
  });
}
