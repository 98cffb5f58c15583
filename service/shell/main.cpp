// fdi-service: subscribes to per-channel samples, runs each group's FDI chain with the plugin
// its config names, publishes health (on change + heartbeat) and one recovered estimate per
// epoch. The pieces: ingest.hpp -> engine.hpp -> publisher.hpp, put together in service_app.hpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "fdi/dds/cli.hpp"
#include "fdi/app.hpp"
#include "fdi/paths.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/dds/security_check.hpp"
#include "service_app.hpp"

int main(int argc, char** argv) {
  CLI::App cli(
      "Subscribes to sensor samples (topic fdi/sample), detects and isolates faulty channels with the\n"
      "isolation plugin each group's config names, and publishes health (fdi/health, on every change\n"
      "and at each heartbeat) and one recovered estimate per epoch (fdi/recovered). Stops cleanly on\n"
      "SIGINT/SIGTERM; under systemd (Type=notify) it reports READY=1, STOPPING=1 and feeds the watchdog.",
      "fdi-service");
  fdi::cli::conventions(cli);
  std::string config_path, level_arg, security_path, state_dir, metrics_listen;
  int domain_arg = -1;
  cli.add_option("--config", config_path, "service config (default: /etc/fdi/service.yaml when installed as a package,\nelse share/fdi/configs/service.yaml beside bin/)")->type_name("FILE");
  fdi::dds::add_domain_option(cli, domain_arg, "DDS domain id 0..232 (default: $FDI_DOMAIN_ID, else the config's domain_id, else 0)");
  cli.add_option("--log-level", level_arg, "trace, debug, info, warn, error, critical, off (default: the config's)")
      ->type_name("LEVEL");
  fdi::dds::add_security_option(cli, security_path)->description(
      "switch DDS Security on with the files this YAML file's `security:` names, instead of the\n"
      "config's `security:` (docs/security.md; scripts/make-pki.sh makes a set per role)");
  cli.add_option("--state-dir", state_dir, "where each group's isolations are persisted (default: the config's state_dir,\n"
                 "else $STATE_DIRECTORY as systemd's StateDirectory= sets it, else not persisted)")
      ->type_name("DIR")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--metrics-listen", metrics_listen, "serve Prometheus metrics on IPV4:PORT (port 0: any free one, logged),\n"
                 "instead of the config's metrics.listen (docs/service.md, \"Metrics\")")
      ->type_name("ADDR:PORT");
  if (int rc = fdi::cli::parse(cli, argc, argv); rc >= 0) return rc;

  spdlog::set_default_logger(spdlog::stderr_color_mt("fdi-service"));  // logs on stderr, like any daemon
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [fdi-service] [%^%l%$] %v");
  fdi::StopSignal signals;  // a signal during start-up is remembered and stops the app as it attaches
  return fdi::run_main<fdi::config::ConfigError, fdi::dds::SecurityError, fdi::PluginError, fdi::service::StateError>(
      "fdi-service", [&] {
        fdi::config::ServiceConfig cfg;
        const int domain = fdi::setup([&] {
          if (config_path.empty()) config_path = fdi::paths::service_config();
          cfg = fdi::config::load_service(config_path);
          if (!security_path.empty()) cfg.security = fdi::config::load_security(security_path);
          if (!state_dir.empty()) cfg.state_dir = state_dir;
          if (!metrics_listen.empty()) {
            if (const std::string why = fdi::config::listen_address_problem(metrics_listen); !why.empty())
              throw fdi::SetupError("--metrics-listen: " + why);
            cfg.metrics_listen = metrics_listen;
          }
          const int d = fdi::dds::resolve_domain(domain_arg, cfg.domain_id);
          fdi::dds::check_security(cfg.security, d);  // here: its one line comes before any log line
          const std::string level = level_arg.empty() ? cfg.log_level : level_arg;
          const auto lv = spdlog::level::from_str(level);
          if (lv == spdlog::level::off && level != "off") throw fdi::SetupError("--log-level: unknown level '" + level + "'");
          spdlog::set_level(lv);
          fdi::dds::load_profiles();
          return d;
        });
        {
          fdi::service::ServiceApp app(cfg, domain);
          spdlog::info("config: {}", config_path);  // after set-up: a set-up error stays one line
          signals.attach(app);
          app.run();
          signals.detach();
        }  // the entities are gone
        spdlog::info("fdi-service: stopped cleanly");
        return 0;
      });
}
