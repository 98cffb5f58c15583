// fdi-service: subscribes to per-channel samples, runs each group's FDI chain with the plugin
// its config names, publishes health (on change + heartbeat) and one recovered estimate per
// epoch. The pieces: ingest.hpp -> engine.hpp -> publisher.hpp, put together in service_app.hpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <iostream>

#include "fdi/dds/cli.hpp"
#include "fdi/paths.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/dds/security_check.hpp"
#include "service_app.hpp"

namespace {
// A signal during start-up is remembered and stops the app as soon as it exists.
std::atomic<bool> g_stop{false};
std::atomic<fdi::service::ServiceApp*> g_app{nullptr};
void on_signal(int) {
  g_stop.store(true);
  if (auto* app = g_app.load()) app->stop();
}
}  // namespace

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
  fdi::dds::add_domain_option(cli, domain_arg, "DDS domain id 0..232 (default: the config's domain_id, else 0)");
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
  fdi::config::ServiceConfig cfg;
  int domain = 0;
  try {
    if (config_path.empty()) config_path = fdi::paths::service_config();
    cfg = fdi::config::load_service(config_path);
    if (!security_path.empty()) cfg.security = fdi::config::load_security(security_path);
    if (!state_dir.empty()) cfg.state_dir = state_dir;
    if (!metrics_listen.empty()) {
      if (const std::string why = fdi::config::listen_address_problem(metrics_listen); !why.empty())
        throw std::invalid_argument("--metrics-listen: " + why);
      cfg.metrics_listen = metrics_listen;
    }
    domain = domain_arg < 0 ? cfg.domain_id : domain_arg;
    fdi::dds::check_security(cfg.security, domain);  // here: its one line comes before any log line
    const std::string level = level_arg.empty() ? cfg.log_level : level_arg;
    const auto lv = spdlog::level::from_str(level);
    if (lv == spdlog::level::off && level != "off") throw std::invalid_argument("--log-level: unknown level '" + level + "'");
    spdlog::set_level(lv);
    fdi::dds::load_profiles();
  } catch (const fdi::config::ConfigError& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  } catch (const fdi::dds::SecurityError& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    fdi::service::ServiceApp app(cfg, domain);
    spdlog::info("config: {}", config_path);  // after set-up: a set-up error stays one line
    g_app.store(&app);
    if (g_stop.load()) app.stop();
    app.run();
    g_app.store(nullptr);
  } catch (const fdi::PluginError& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  } catch (const fdi::service::StateError& e) {  // a state file that cannot be trusted (docs/service.md)
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  } catch (const fdi::dds::SecurityError& e) {  // a bad security file: a config error
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fdi-service: " << e.what() << "\n";
    return 1;
  }
  spdlog::info("fdi-service: stopped cleanly");
  return 0;
}
