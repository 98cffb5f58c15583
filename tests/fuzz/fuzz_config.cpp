// Fuzz target `config`: every YAML loader of the project on the same text, each from the
// directory its shipped files live in (so that relative references resolve as they do for the
// real files): service, group, sensor model, scenario, experiment, attitude study, recording
// format. A ConfigError (file:line: key) is the expected outcome of a bad file; a crash, UB, a
// leak or any other exception escaping a loader is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "attitude_config.hpp"
#include "experiment_config.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/recording/recording_io.hpp"
#include "fdi/service/service_config.hpp"
#include "fuzz_common.hpp"
#include "scenario_config.hpp"

namespace {

using fdi::fuzz::source_path;

template <typename F>
void expect_config_error_only(const char* loader, F&& load) {
  try {
    load();
    if (std::getenv("FDI_FUZZ_VERBOSE")) std::fprintf(stderr, "  %s: loaded\n", loader);
  } catch (const fdi::config::ConfigError& e) {
    // the expected outcome of a bad file
    if (std::getenv("FDI_FUZZ_VERBOSE")) std::fprintf(stderr, "  %s: %s\n", loader, e.what());
    return;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loader %s let a non-ConfigError escape: %s\n", loader, e.what());
    FDI_FUZZ_CHECK(false, "only ConfigError may leave a loader");
  }
}

/// Paths the harness will not let a loader open: device and kernel files can block or be
/// endless (reading them is not what the fuzzing is about).
bool names_special_files(const std::string& text) {
  for (const char* p : {"/dev", "/proc", "/sys", "/run"})
    if (text.find(p) != std::string::npos) return true;
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fdi::config;
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  if (names_special_files(yaml)) return 0;
  const std::string configs = source_path("configs");
  expect_config_error_only("service", [&] { parse_service(yaml, "fuzz-service.yaml", configs); });
  expect_config_error_only("group", [&] { parse_group(yaml, "fuzz-group.yaml", configs + "/groups"); });
  expect_config_error_only("sensor", [&] { parse_sensor_model(yaml, "fuzz-sensor.yaml", configs + "/sensors"); });
  expect_config_error_only("scenario", [&] { parse_scenario(yaml, "fuzz-scenario.yaml", configs + "/scenarios"); });
  expect_config_error_only("experiment", [&] { parse_experiment(yaml, "fuzz-experiment.yaml", configs + "/experiments"); });
  expect_config_error_only("attitude", [&] { parse_attitude_study(yaml, "fuzz-study.yaml", configs + "/studies"); });
  expect_config_error_only("recording_format", [&] {
    fdi::recording::recording_format_from(Document::parse(yaml, "fuzz-format.yaml", configs + "/recordings").top("recording_format"));
  });
  return 0;
}
