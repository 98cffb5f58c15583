#pragma once
// The service's operator-command channel (DDS): reads fdi/command, hands each command
// addressed to this service (`service` == its name or "") to the worker thread through a small
// queue, and answers each one on fdi/command_reply. The listener only copies the command and
// its sender's authenticated subject name; the worker decodes it (decode_command) and the
// engine runs it. docs/service.md, "Operator commands".
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "fdi/dds/domain.hpp"
#include "fdi/service/engine.hpp"
#include "fdi.h"

namespace fdi::service {

/// One command off the wire and who sent it.
struct ReceivedCommand {
  fdi::msg::Command command;
  std::string sender;  // authenticated subject name, "" = unknown (unsecured domain)
};

/// How the service names a sender in its log: the subject name, or "an unauthenticated sender".
std::string sender_text(const std::string& subject);

/// What the service does with one command before the engine sees it: refused on a domain
/// without DDS Security unless `allow_unsecured_commands`; SWITCH_STRATEGY's file loaded
/// (relative to the config's directory; a config error is a refusal naming it). On success
/// `req` is what to hand to Engine::execute and the outcome is accepted with an empty reason.
CommandOutcome decode_command(const fdi::msg::Command& c, bool secured, const config::ServiceConfig& cfg, CommandRequest& req);

class CommandChannel : public eprosima::fastdds::dds::DataReaderListener {
 public:
  static constexpr std::size_t kMaxQueued = 64;  // commands waiting for the worker; more are dropped (counted)

  /// Makes the command reader and the reply writer on `domain` (throws std::runtime_error).
  CommandChannel(dds::Domain& domain, std::string service_name);
  ~CommandChannel() override;
  CommandChannel(const CommandChannel&) = delete;
  CommandChannel& operator=(const CommandChannel&) = delete;

  /// The worker's side: the commands received since the last call (no wait).
  void drain(std::vector<ReceivedCommand>& out);
  /// Commands dropped because the queue was full, since start.
  std::uint64_t dropped() const;
  /// Writes the reply to one command.
  void reply(const ReceivedCommand& c, const CommandOutcome& o);

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

 private:
  dds::Domain& domain_;
  std::string name_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  mutable std::mutex mu_;
  std::vector<ReceivedCommand> queue_;
  std::uint64_t dropped_ = 0;
};

}  // namespace fdi::service
