#include "commands.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "fdi/config/group_config.hpp"
#include "fdi/dds/wire.hpp"

namespace fdi::service {

using eprosima::fastdds::dds::DataReader;
using eprosima::fastdds::dds::SampleInfo;

std::string sender_text(const std::string& subject) { return subject.empty() ? "an unauthenticated sender" : subject; }

CommandOutcome decode_command(const fdi::msg::Command& c, bool secured, const config::ServiceConfig& cfg, CommandRequest& req) {
  if (!secured && !cfg.allow_unsecured_commands)
    return {false,
            "commands are refused on a domain without DDS Security (anyone could send them); secure the service "
            "(security:, docs/security.md) or set allow_unsecured_commands: true in its config"};
  req = CommandRequest{};
  req.group = c.group_id().to_string();
  switch (c.kind()) {
    case fdi::msg::CLEAR_ISOLATION:
      req.kind = CommandRequest::Kind::clear_isolation;
      req.channel = c.channel_id();
      break;
    case fdi::msg::RECALIBRATE: req.kind = CommandRequest::Kind::recalibrate; break;
    case fdi::msg::SWITCH_STRATEGY: {
      req.kind = CommandRequest::Kind::switch_strategy;
      const std::string arg = c.argument().to_string();
      if (arg.empty()) return {false, "SWITCH_STRATEGY needs a group config file (argument)"};
      req.switch_file = arg.front() == '/' ? arg : (cfg.config_dir.empty() ? "." : cfg.config_dir) + "/" + arg;
      try {
        req.switch_to = config::load_group(req.switch_file);
      } catch (const config::ConfigError& e) {
        return {false, e.what()};
      } catch (const std::exception& e) {  // the model's own checks (ModelError)
        return {false, req.switch_file + ": " + e.what()};
      }
      break;
    }
    default: return {false, "unknown command kind " + std::to_string(static_cast<int>(c.kind()))};
  }
  return {true, ""};
}

CommandChannel::CommandChannel(dds::Domain& domain, std::string service_name) : domain_(domain), name_(std::move(service_name)) {
  writer_ = domain_.make_command_reply_writer();
  reader_ = domain_.make_command_reader(this, eprosima::fastdds::dds::StatusMask::data_available());
}

CommandChannel::~CommandChannel() {
  dds::Domain::retire({reader_});  // the listener pushes into queue_ (Domain::retire)
}

void CommandChannel::on_data_available(DataReader* reader) {
  fdi::msg::Command c;
  SampleInfo info;
  while (reader->take_next_sample(&c, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (c.service().size() > 0 && c.service().to_string() != name_) continue;  // for another service
    ReceivedCommand rc{c, domain_.subject_of(info.publication_handle)};
    std::lock_guard<std::mutex> lock(mu_);
    if (queue_.size() >= kMaxQueued) {
      ++dropped_;
      continue;
    }
    queue_.push_back(std::move(rc));
  }
}

void CommandChannel::drain(std::vector<ReceivedCommand>& out) {
  out.clear();
  std::lock_guard<std::mutex> lock(mu_);
  out.swap(queue_);
}

std::uint64_t CommandChannel::dropped() const {
  std::lock_guard<std::mutex> lock(mu_);
  return dropped_;
}

void CommandChannel::reply(const ReceivedCommand& c, const CommandOutcome& o) {
  fdi::msg::CommandReply r;
  r.request_id(c.command.request_id());
  r.service(name_.substr(0, 31));
  r.group_id(c.command.group_id());
  r.kind(c.command.kind());
  r.result(o.accepted ? fdi::msg::COMMAND_ACCEPTED : fdi::msg::COMMAND_REFUSED);
  r.reason(o.reason.substr(0, 255));
  r.sender(c.sender.substr(0, 255));
  r.timestamp_ns(dds::wall_ns());
  writer_->write(&r);
}

}  // namespace fdi::service
