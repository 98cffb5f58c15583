#pragma once
// fdi-ctl's Application (the hello_world shape): the constructor makes the participant and the
// reply reader, run() sends one command and prints the replies (prose, or with --json one JSON
// object per reply), stop() ends the wait; the Domain deletes the entities.
#include <atomic>
#include <string>

#include "fdi/dds/domain.hpp"
#include "fdi.h"

namespace fdi::ctl {

/// Exit statuses: 0 accepted, 1 refused (by a service or the access control), 2 usage, 3 no reply.
inline constexpr int kAccepted = 0, kRefused = 1, kUsage = 2, kNoReply = 3;

/// The "schema" of --json's replies (docs/service.md, "Operator commands").
using fdi::dds::kJsonSchema;

struct Options {
  int domain = 0;  // resolved: --domain, FDI_DOMAIN_ID, 0
  std::string security_file;
  fdi::config::SecurityConfig security;
  std::string service;  // "" = every service
  double timeout_s = 5.0;
  std::string group;
  int channel = -1;
  std::string file;
  bool json = false;  // one JSON object per reply on stdout
};

/// One reply as --json prints it: {"schema": 1, then the CommandReply's fields by their IDL
/// names; kind and result as the IDL's enumerator names}.
std::string reply_json(const fdi::msg::CommandReply& r);

class CtlApp {
 public:
  explicit CtlApp(Options opt);
  CtlApp(const CtlApp&) = delete;
  CtlApp& operator=(const CtlApp&) = delete;

  /// Sends the command and waits for the replies: kAccepted, kRefused or kNoReply.
  int run(fdi::msg::CommandKind kind);
  /// From any thread or a signal handler: stop waiting (then as no reply).
  void stop() { stop_.store(true); }

 private:
  Options opt_;
  fdi::dds::Domain domain_;
  eprosima::fastdds::dds::DataReader* replies_ = nullptr;
  std::atomic<bool> stop_{false};
};

}  // namespace fdi::ctl
