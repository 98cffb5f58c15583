#include "ctl_app.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <random>
#include <thread>

namespace fd = fdi::dds;
using eprosima::fastdds::dds::DataReader;
using eprosima::fastdds::dds::DataWriter;
using eprosima::fastdds::dds::SampleInfo;

namespace fdi::ctl {

namespace {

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


}  // namespace

std::string reply_json(const fdi::msg::CommandReply& r) {
  nlohmann::ordered_json o;
  o["schema"] = kJsonSchema;
  o["request_id"] = r.request_id().to_string();
  o["service"] = r.service().to_string();
  o["group_id"] = r.group_id().to_string();
  o["kind"] = fd::to_string(r.kind());
  o["result"] = fd::to_string(r.result());
  o["reason"] = r.reason().to_string();
  o["sender"] = r.sender().to_string();
  o["timestamp_ns"] = r.timestamp_ns();
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

CtlApp::CtlApp(Options opt) : opt_(std::move(opt)), domain_(opt_.domain, "fdi-ctl", opt_.security) {
  replies_ = domain_.make_command_reply_reader();
}

int CtlApp::run(fdi::msg::CommandKind kind) {
  const Options& opt = opt_;
  DataReader* replies = replies_;
  DataWriter* writer = nullptr;
  try {
    // The access control's refusal is said below in one line; Fast DDS's own log of it (its
    // console, on stdout) would bury it. Start-up problems were logged before this point.
    eprosima::fastdds::dds::Log::Flush();
    eprosima::fastdds::dds::Log::ClearConsumers();
    writer = domain_.make_command_writer();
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
    if (std::chrono::steady_clock::now() >= deadline || stop_.load()) {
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
  while (got < expected && std::chrono::steady_clock::now() < deadline && !stop_.load()) {
    while (got < expected && replies->take_next_sample(&r, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || r.request_id().to_string() != c.request_id().to_string()) continue;
      ++got;
      const bool ok = r.result() == fdi::msg::COMMAND_ACCEPTED;
      if (!ok) ++refused;
      if (opt.json)
        std::cout << reply_json(r) << "\n";
      else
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

}  // namespace fdi::ctl
