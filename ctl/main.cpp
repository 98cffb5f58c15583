// fdi-ctl: sends one operator command to the FDI service(s) on a domain (topic fdi/command)
// and prints their replies (fdi/command_reply): clear an isolation, recalibrate a group, switch
// a group's strategy. docs/service.md, "Operator commands". The app: ctl_app.hpp.
#include <iostream>
#include <string>

#include "ctl_app.hpp"
#include "fdi/dds/cli.hpp"
#include "fdi/dds/security_check.hpp"

namespace fd = fdi::dds;

int main(int argc, char** argv) {
  CLI::App cli(
      "Sends one operator command to the FDI service(s) on a DDS domain (topic fdi/command) and prints\n"
      "each reply (fdi/command_reply): the result, the reason and the sender name the service saw.\n"
      "A service accepts commands only on a secured domain (an operator identity), or when its config\n"
      "says allow_unsecured_commands: true.",
      "fdi-ctl");
  fdi::cli::conventions(cli);
  cli.footer("Exit status: 0 accepted, 1 refused (by a service, or by the access control), 2 bad arguments or\n"
             "configuration, 3 no reply within --timeout.");
  cli.require_subcommand(1, 1);
  fdi::ctl::Options opt;
  int domain_arg = -1;
  fd::add_domain_option(cli, domain_arg);
  cli.add_flag("--json", opt.json, "print each reply as one JSON object on a line (schema 1: its IDL fields) instead of prose");
  fd::add_security_option(cli, opt.security_file);
  cli.add_option("--service", opt.service, "only the service of this name (its config's `name`; default: every service)")
      ->type_name("NAME");
  cli.add_option("--timeout", opt.timeout_s, "wait up to S seconds for a service, then for its reply (default 5)")
      ->type_name("S")
      ->check(fd::positive_number("seconds > 0"));
  CLI::App* clear = cli.add_subcommand("clear", "release a group's isolation (after the sensor was replaced)");
  clear->add_option("GROUP", opt.group, "group id")->required();
  clear->add_option("--channel", opt.channel, "the channel_id to release (default: every isolated channel)")
      ->type_name("C")
      ->transform(fd::whole_number(0, 63, "a channel_id from 0 to 63"));
  CLI::App* recal = cli.add_subcommand("recalibrate", "restart a group's strategy and its calibration");
  recal->add_option("GROUP", opt.group, "group id")->required();
  CLI::App* sw = cli.add_subcommand("switch", "load another strategy for a group (a group config of the same hardware)");
  sw->add_option("GROUP", opt.group, "group id")->required();
  sw->add_option("FILE", opt.file, "group config file, relative to the service's config directory or absolute")->required();
  for (CLI::App* sub : {clear, recal, sw}) sub->set_help_flag("-h,--help", "print this help and exit");
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;
  const fdi::msg::CommandKind kind =
      clear->parsed() ? fdi::msg::CLEAR_ISOLATION : recal->parsed() ? fdi::msg::RECALIBRATE : fdi::msg::SWITCH_STRATEGY;
  fdi::StopSignal signals;
  return fdi::run_main<fdi::config::ConfigError, fd::SecurityError>("fdi-ctl", [&] {
    fdi::setup([&] {
      if (opt.file.size() > 255 || opt.group.size() > 31 || opt.service.size() > 31)
        throw fdi::SetupError("GROUP and --service have at most 31 characters, FILE at most 255");
      opt.domain = fd::resolve_domain(domain_arg);
      if (!opt.security_file.empty()) opt.security = fdi::config::load_security(opt.security_file);
      fd::load_profiles();
    });
    fdi::ctl::CtlApp app(opt);
    signals.attach(app);
    const int rc = app.run(kind);
    signals.detach();
    return rc;
  });
}
