// fdi-ctl: sends one operator command to the FDI service(s) on a domain (topic fdi/command)
// and prints their replies (fdi/command_reply): clear an isolation, recalibrate a group, switch
// a group's strategy. docs/service.md, "Operator commands".
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "fdi/dds/cli.hpp"
#include "fdi/dds/domain.hpp"
#include "fdi.h"
#include "fdi/dds/security_check.hpp"

namespace fd = fdi::dds;
using eprosima::fastdds::dds::DataReader;
using eprosima::fastdds::dds::DataWriter;
using eprosima::fastdds::dds::SampleInfo;

namespace {

constexpr int kAccepted = 0, kRefused = 1, kUsage = 2, kNoReply = 3;

struct Options {
  int domain = 0;
  std::string security_file;
  fdi::config::SecurityConfig security;
  std::string service;  // "" = every service
  double timeout_s = 5.0;
  std::string group;
  int channel = -1;
  std::string file;
};

/// Unique per sender: host, pid, wall clock and a random part.
std::string fresh_request_id() {
  char host[64] = {0};
  gethostname(host, sizeof host - 1);
  std::random_device rd;
  return std::string(host).substr(0, 24) + "-" + std::to_string(getpid()) + "-" + std::to_string(fd::wall_ns() % 1000000000000) +
         "-" + std::to_string(rd() % 100000);
}

const char* kind_name(fdi::msg::CommandKind k) {
  switch (k) {
    case fdi::msg::CLEAR_ISOLATION: return "clear";
    case fdi::msg::RECALIBRATE: return "recalibrate";
    case fdi::msg::SWITCH_STRATEGY: return "switch";
  }
  return "?";
}

int send(const Options& opt, fdi::msg::CommandKind kind) {
  fd::Domain domain(opt.domain, "fdi-ctl", opt.security);
  DataReader* replies = domain.make_command_reply_reader();
  DataWriter* writer = nullptr;
  try {
    // The access control's refusal is said below in one line; Fast DDS's own log of it (its
    // console, on stdout) would bury it. Start-up problems were logged before this point.
    eprosima::fastdds::dds::Log::Flush();
    eprosima::fastdds::dds::Log::ClearConsumers();
    writer = domain.make_command_writer();
  } catch (const std::runtime_error&) {
    std::cerr << "fdi-ctl: this identity may not send commands: DDS Security's access control refused a writer of "
              << fd::kCommandTopic << (opt.security.enabled() ? " (" + opt.security.permissions + ")" : std::string()) << "\n";
    return kRefused;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.timeout_s);
  // both ways matched: the command reaches a service, and its reply reaches us (VOLATILE: a
  // reply written before our reader is matched would be lost)
  eprosima::fastdds::dds::PublicationMatchedStatus pm;
  eprosima::fastdds::dds::SubscriptionMatchedStatus sm;
  for (;;) {
    writer->get_publication_matched_status(pm);
    replies->get_subscription_matched_status(sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::cerr << "fdi-ctl: no service " << (opt.service.empty() ? "" : "'" + opt.service + "' ") << "reads commands on domain "
                << opt.domain << " (waited " << opt.timeout_s << " s)\n";
      return kNoReply;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // other services' readers, if any, match too
  writer->get_publication_matched_status(pm);
  const int expected = opt.service.empty() ? pm.current_count : 1;

  fdi::msg::Command c;
  c.request_id(fresh_request_id());
  c.service(opt.service);
  c.group_id(opt.group);
  c.kind(kind);
  c.channel_id(static_cast<std::int16_t>(opt.channel));
  c.argument(opt.file);
  c.timestamp_ns(fd::wall_ns());
  writer->write(&c);

  int got = 0, refused = 0;
  fdi::msg::CommandReply r;
  SampleInfo info;
  while (got < expected && std::chrono::steady_clock::now() < deadline) {
    while (got < expected && replies->take_next_sample(&r, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || r.request_id().to_string() != c.request_id().to_string()) continue;
      ++got;
      const bool ok = r.result() == fdi::msg::COMMAND_ACCEPTED;
      if (!ok) ++refused;
      std::cout << r.service() << ": " << kind_name(kind) << " " << r.group_id() << ": " << (ok ? "ACCEPTED" : "REFUSED") << ": "
                << r.reason() << " (sender as the service saw it: " << (r.sender().size() == 0 ? std::string("unauthenticated") : r.sender().to_string()) << ")\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::cout.flush();
  if (got == 0) {
    std::cerr << "fdi-ctl: no reply to request " << c.request_id() << " within " << opt.timeout_s << " s\n";
    return kNoReply;
  }
  if (got < expected) std::cerr << "fdi-ctl: " << got << " of " << expected << " services replied within " << opt.timeout_s << " s\n";
  return refused > 0 ? kRefused : kAccepted;
}

}  // namespace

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
  Options opt;
  fd::add_domain_option(cli, opt.domain, "DDS domain id 0..232 (default 0)");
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
  if (opt.file.size() > 255 || opt.group.size() > 31 || opt.service.size() > 31) {
    std::cerr << "fdi-ctl: GROUP and --service have at most 31 characters, FILE at most 255\n";
    return kUsage;
  }
  const fdi::msg::CommandKind kind =
      clear->parsed() ? fdi::msg::CLEAR_ISOLATION : recal->parsed() ? fdi::msg::RECALIBRATE : fdi::msg::SWITCH_STRATEGY;
  try {
    if (!opt.security_file.empty()) opt.security = fdi::config::load_security(opt.security_file);
    fd::load_profiles();
  } catch (const fdi::config::ConfigError& e) {
    std::cerr << "fdi-ctl: " << e.what() << "\n";
    return kUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi-ctl: " << e.what() << "\n";
    return kUsage;
  }
  try {
    return send(opt, kind);
  } catch (const fd::SecurityError& e) {
    std::cerr << "fdi-ctl: " << e.what() << "\n";
    return kUsage;
  } catch (const std::exception& e) {
    std::cerr << "fdi-ctl: " << e.what() << "\n";
    return 1;
  }
}
