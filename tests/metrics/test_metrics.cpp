// The service's Prometheus endpoint without DDS: an engine fed with samples (one NaN), the
// Metrics class updated as the worker loop does, and its /metrics text read back with a plain
// HTTP GET on loopback. Also the `metrics:` config key and its address check.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fdi/service/engine.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/service/service_config.hpp"
#include "fdi/simulation/sensor_model.hpp"
#include "metrics.hpp"
#include "fdi/dds/wire.hpp"

using namespace fdi;
using fdi::service::Engine;
using fdi::service::EngineOutput;
using fdi::service::Event;
using fdi::service::IngestCounters;
using fdi::service::Metrics;

namespace {

constexpr std::int64_t ms = 1'000'000;

/// GET /metrics from 127.0.0.1:port, the body (HTTP/1.0: the server closes when done).
std::string scrape(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0);
  const std::string req = "GET /metrics HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
  REQUIRE(::send(fd, req.data(), req.size(), 0) == static_cast<ssize_t>(req.size()));
  std::string got;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  REQUIRE(got.rfind("HTTP/1.", 0) == 0);
  REQUIRE(got.find(" 200 ") != std::string::npos);
  const auto body = got.find("\r\n\r\n");
  REQUIRE(body != std::string::npos);
  return got.substr(body + 4);
}

/// The value of the one series of `name` whose line has every label of `labels` (e.g.
/// `verdict="nan"`); throws when there is none.
double value_of(const std::string& text, const std::string& name, const std::vector<std::string>& labels = {}) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(name + "{", 0) != 0 && line.rfind(name + " ", 0) != 0) continue;
    bool all = true;
    for (const auto& l : labels) all = all && line.find(l) != std::string::npos;
    if (all) return std::stod(line.substr(line.rfind(' ') + 1));
  }
  throw std::runtime_error("no series " + name + " with those labels in:\n" + text);
}

config::ServiceConfig service_config() {
  config::ServiceConfig cfg;
  cfg.name = "metrics-test";
  cfg.alignment.buffer_epochs = 16;
  cfg.alignment.timeout_ns = 50 * ms;
  cfg.alignment.stale_ns = 200 * ms;
  cfg.ownership_strength = 7;
  config::ServiceGroup g;
  g.id = "gyro";
  g.group = config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/four_main.yaml");
  cfg.groups.push_back(g);
  return cfg;
}

}  // namespace

TEST_CASE("endpoint serves samples by verdict, epochs, state, latency, queue and ownership", "[metrics]") {
  // GIVEN an engine of one 4-main group and its metrics on a free loopback port
  const config::ServiceConfig cfg = service_config();
  Engine engine(cfg);
  Metrics metrics("127.0.0.1:0", engine.config());
  REQUIRE(metrics.port() > 0);
  SensorArray sensors(cfg.groups[0].group.h, cfg.groups[0].group.sensors, 0.01, 21);
  IngestCounters counters;
  EngineOutput out;
  std::vector<Event> batch;
  std::int64_t t = 5000 * ms;
  std::uint64_t epochs = 0;
  std::size_t max_batch = 0;

  // WHEN 100 epochs of 4 channels come (channel 1 of epoch 50 is NaN), stamped 2 ms ago, and
  // the loop's pass (engine then metrics) runs once per epoch; the ingest dropped 3 samples
  for (long k = 0; k < 100; ++k) {
    double v[4];
    sensors.sample(k, Eigen::Vector3d(0.5, -0.25, 1.0), v);
    batch.clear();
    for (int c = 0; c < 4; ++c) {
      Event e;
      e.group = 0;
      e.channel = c;
      e.epoch = static_cast<std::uint64_t>(k);
      e.value = (k == 50 && c == 1) ? std::nan("") : v[c];
      e.timestamp_ns = fdi::dds::wall_ns() - 2 * ms;
      e.arrival_ns = t;
      batch.push_back(e);
    }
    for (const Event& e : batch) engine.consume(e);
    out.clear();
    counters.overrun = k >= 90 ? 3 : 0;
    engine.step(t, counters, out);
    epochs += out.recovered.size();
    max_batch = std::max(max_batch, batch.size());
    metrics.update(batch, out, counters, engine);
    t += 10 * ms;
  }
  metrics.set_owner(0, false);
  const std::string text = scrape(metrics.port());

  // THEN the counters are the totals, per verdict
  CHECK(value_of(text, "fdi_samples_total", {"group=\"gyro\"", "verdict=\"accepted\""}) == 399);
  CHECK(value_of(text, "fdi_samples_total", {"verdict=\"nan\""}) == 1);
  CHECK(value_of(text, "fdi_samples_total", {"verdict=\"duplicate\""}) == 0);
  CHECK(value_of(text, "fdi_samples_total", {"verdict=\"conflicting\""}) == 0);
  CHECK(epochs > 80);
  CHECK(value_of(text, "fdi_epochs_total", {"group=\"gyro\""}) == static_cast<double>(epochs));
  CHECK(value_of(text, "fdi_group_last_epoch", {"group=\"gyro\""}) == static_cast<double>(engine.monitor(0).last_health().last_epoch));
  CHECK(engine.monitor(0).last_health().last_epoch > 80);
  CHECK(value_of(text, "fdi_ingest_queue_overruns_total") == 3);
  CHECK(value_of(text, "fdi_ingest_queue_depth") == 4);
  // the state is one-hot, the current state of the group's health
  const GroupState now = engine.monitor(0).last_health().state;
  for (const char* s : {"NOMINAL", "FAULT_DETECTED", "ISOLATED", "DEGRADED", "STALE"})
    CHECK(value_of(text, "fdi_group_state", {"state=\"" + std::string(s) + "\""}) == (std::string(s) == to_string(now) ? 1 : 0));
  CHECK(std::string(to_string(now)) == "NOMINAL");
  CHECK(value_of(text, "fdi_isolated_channels", {"group=\"gyro\""}) == 0);
  CHECK(value_of(text, "fdi_strategy_disabled", {"group=\"gyro\""}) == 0);
  CHECK(value_of(text, "fdi_strategy_errors_total", {"group=\"gyro\""}) == 0);
  // every recovered estimate's latency (>= 2 ms, well under 1 s) is in the histogram
  CHECK(value_of(text, "fdi_recovered_latency_seconds_count", {"group=\"gyro\""}) == static_cast<double>(epochs));
  CHECK(value_of(text, "fdi_recovered_latency_seconds_bucket", {"le=\"0.001\""}) == 0);
  CHECK(value_of(text, "fdi_recovered_latency_seconds_bucket", {"le=\"1\""}) == static_cast<double>(epochs));
  CHECK(value_of(text, "fdi_recovered_latency_seconds_bucket", {"le=\"0.0001\""}) == 0);
  // ownership: the strength from the config, the owner flag as set
  CHECK(value_of(text, "fdi_ownership_strength") == 7);
  CHECK(value_of(text, "fdi_ownership_owner", {"group=\"gyro\""}) == 0);
  CHECK(text.find("service=\"metrics-test\"") != std::string::npos);

  // AND a second endpoint on the same port is refused with a message naming the address
  const std::string taken = "127.0.0.1:" + std::to_string(metrics.port());
  try {
    Metrics again(taken, engine.config());
    FAIL("a second endpoint listened on " << taken);
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("metrics: cannot listen on " + taken) != std::string::npos);
  }
}

TEST_CASE("listen address is IPV4:PORT, config key names file:line", "[metrics]") {
  CHECK(config::listen_address_problem("127.0.0.1:9464").empty());
  CHECK(config::listen_address_problem("0.0.0.0:0").empty());
  CHECK(config::listen_address_problem("10.1.2.3:65535").empty());
  for (const char* bad : {"9464", "127.0.0.1", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:94x4", "localhost:9464",
                          "127.0.0:9464", "127.0.0.256:9464", "1.2.3.4.:80", ":9464", "[::1]:9464", "127.0.0.1:-1"})
    CHECK_FALSE(config::listen_address_problem(bad).empty());

  const std::string head = "service:\n  groups:\n    - {id: gyro, quantity: angular_rate, config: " + std::string(FDI_SOURCE_DIR) +
                           "/configs/groups/four_main.yaml}\n";
  CHECK(config::parse_service(head, "s.yaml").metrics_listen.empty());
  CHECK(config::parse_service(head + "  metrics: {listen: \"127.0.0.1:9464\"}\n", "s.yaml").metrics_listen == "127.0.0.1:9464");
  try {
    config::parse_service(head + "  metrics:\n    listen: 127.0.0.1:99999\n", "s.yaml");
    FAIL("a bad port was taken");
  } catch (const config::ConfigError& e) {
    CHECK(e.line() == 5);
    CHECK(e.key() == "service.metrics.listen");
    CHECK(std::string(e.what()).find("s.yaml:5") != std::string::npos);
  }
  CHECK_THROWS_AS(config::parse_service(head + "  metrics: {port: 9464}\n", "s.yaml"), config::ConfigError);
}
