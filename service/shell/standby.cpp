#include "standby.hpp"

#include "fdi/service/state_store.hpp"

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace fdi::service {

using namespace eprosima::fastdds::dds;

namespace {
constexpr std::int64_t kMs = 1'000'000;
/// A worker pass later than this after the one before: the process was stopped or starved.
constexpr long kStallMs = 500;
/// After a reader of fdi/health joins: the health again every kJoinRepublishMs, this many times.
constexpr long kJoinRepublishMs = 50;
constexpr int kJoinRepublishCount = 20;
}

StandbyWatch::StandbyWatch(dds::Domain& domain, const config::ServiceConfig& cfg, const DataWriter* own_arbitration_writer,
                           std::int64_t start_ns)
    : domain_(domain), cfg_(cfg), own_handle_(own_arbitration_writer->get_instance_handle()), groups_(cfg.groups.size()) {
  // (A service identity made before hot standby may not read fdi/health or fdi/standby: then
  // this instance cannot see who owns a group, and says so once; it still writes.)
  try {
    reader_ = cfg_.exclusive_outputs ? domain_.make_health_reader(nullptr, StatusMask::none(), dds::Ownership::exclusive)
                                     : domain_.make_standby_reader();
  } catch (const std::runtime_error& e) {
    reader_ = nullptr;
    reader_error_ = e.what();
  }
  adopt_ = domain_.secured() || cfg_.adopt_unsecured_isolations;
  if (cfg_.ownership_strength > 0 && cfg_.takeover_warmup_ms > 0) {
    hold_until_ns_ = start_ns + cfg_.takeover_warmup_ms * kMs;
    hold_started_ns_ = start_ns;
    held_ = true;
  }
}

bool StandbyWatch::note_owner(std::size_t gi, bool own, const std::string& name, std::vector<LogLine>& logs) {
  GroupView& g = groups_[gi];
  const bool changed = !g.known || g.owner != own || (!own && g.owner_name != name);
  const bool became_owner = own && (!g.known || !g.owner);
  // taken from another instance: it writes until it reads this one's sample, so this one waits
  if (became_owner && g.known) {
    g.writes_from_ns = now_ns_ + kHandoverMs * kMs;
    republish_at_ns_.push_back(g.writes_from_ns);
    std::sort(republish_at_ns_.begin(), republish_at_ns_.end());
  }
  g.known = true;
  g.owner = own;
  g.owner_name = own ? std::string() : name;
  if (!changed) return false;
  const std::string& id = cfg_.groups[gi].id;
  if (own)
    logs.push_back({LogLevel::info, fmt::format("group {}: this instance owns the group's outputs (ownership strength {})", id,
                                                cfg_.ownership_strength)});
  else
    logs.push_back({LogLevel::info, fmt::format("group {}: '{}' owns the group's outputs; this instance (strength {}) stands by",
                                                id, name.empty() ? std::string("another instance") : name,
                                                cfg_.ownership_strength)});
  return became_owner;
}

void StandbyWatch::republish_soon(std::int64_t now_ns, Engine& engine, long step_ms, int count) {
  engine.republish_health();
  for (int i = 1; i <= count; ++i) republish_at_ns_.push_back(now_ns + i * step_ms * kMs);
  std::sort(republish_at_ns_.begin(), republish_at_ns_.end());
}

void StandbyWatch::check_stall(std::int64_t now_ns, std::vector<LogLine>& logs) {
  // A stalled worker (SIGSTOP, starvation): another instance has served meanwhile, and this
  // one's pipeline is behind; it holds its outputs again while it catches up.
  const std::int64_t gap_ns = worker_gap_.tick(now_ns);
  if (cfg_.ownership_strength == 0 || cfg_.takeover_warmup_ms == 0 || gap_ns <= kStallMs * kMs) return;
  if (!held_) hold_started_ns_ = now_ns;
  hold_until_ns_ = std::max(hold_until_ns_, now_ns + cfg_.takeover_warmup_ms * kMs);
  held_ = true;
  logs.push_back({LogLevel::warn, fmt::format("the worker was stalled for {} ms (more than {} ms): outputs held for at least {} ms "
                                              "while it catches up",
                                              gap_ns / kMs, kStallMs, cfg_.takeover_warmup_ms)});
}

bool StandbyWatch::warm(std::int64_t now_ns, const Engine& engine) const {
  if (now_ns < hold_until_ns_) return false;
  if (now_ns - hold_started_ns_ >= 5 * cfg_.takeover_warmup_ms * kMs) return true;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const GroupView& g = groups_[gi];
    if (!g.known || g.owner || g.owner_stale) continue;
    if (engine.monitor(gi).last_health().state == GroupState::stale) return false;
  }
  return true;
}

void StandbyWatch::poll(std::int64_t now_ns, Engine& engine, EngineOutput& out, bool health_reader_joined) {
  now_ns_ = now_ns;
  check_stall(now_ns, out.logs);
  // A reader of fdi/health joined: a VOLATILE one (default QoS, ROS 2's default) gets no stored
  // sample, so the health goes out now and every 50 ms for 1 s. (Once is not enough: a Cyclone
  // DDS reader, best-effort or reliable, was measured to drop what came in its first ~100 ms or
  // more after both sides had matched, 10 joins in 18, and got the heartbeat health after; this
  // cadence got every join within 200 ms of its match: docs/wire-contract.md, "Late joiners".)
  if (health_reader_joined) {
    republish_soon(now_ns, engine, kJoinRepublishMs, kJoinRepublishCount);
    out.logs.push_back({LogLevel::debug, "a reader of fdi/health joined: the health goes out now and every 50 ms for 1 s"});
  }

  if (!reader_) {
    if (!reader_error_.empty()) {
      out.logs.push_back({LogLevel::warn, fmt::format("hot standby: this instance cannot read {} ({}; DDS Security's "
                                                      "permissions of this identity?): it does not know which instance owns a "
                                                      "group, adopts no isolation, and holds its outputs only by time",
                                                      cfg_.exclusive_outputs ? dds::kHealthTopic : dds::kStandbyTopic,
                                                      reader_error_)});
      reader_error_.clear();
    }
    if (held_ && now_ns >= hold_until_ns_) {
      held_ = false;
      engine.republish_health();
    }
    return;
  }
  SampleInfo info;
  while (reader_->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const int gi = engine.group_index(sample_.group_id().to_string());
    if (gi < 0) continue;
    const auto g = static_cast<std::size_t>(gi);
    const bool own = info.publication_handle == own_handle_;
    const std::string name = own ? std::string() : domain_.name_of(info.publication_handle);
    // this instance owns it now (the old owner left, or this one came back stronger): its health
    // goes out at once (on the SHARED outputs, once the handover wait is over)
    if (note_owner(g, own, name, out.logs)) engine.republish_health();
    if (own) continue;
    groups_[g].owner_stale = sample_.state() == fdi::msg::STALE;
    // Only from an authenticated owner (DDS Security: a participant allowed to write fdi/health),
    // or when the config trusts the unsecured domain: anyone can write fdi/health there, and an
    // adopted isolation takes a healthy sensor out of the estimate.
    if (!adopt_) continue;
    std::vector<int> theirs(sample_.isolated_channels().begin(), sample_.isolated_channels().end());
    const std::vector<int> taken = engine.adopt_isolations(g, theirs, out);
    if (!taken.empty()) {
      out.logs.push_back({LogLevel::warn, fmt::format("group {}: adopted the isolation of {} from '{}', the instance that owns "
                                                      "the group's outputs",
                                                      cfg_.groups[g].id, channels_text(taken),
                                                      name.empty() ? std::string("another instance") : name)});
    }
  }

  // Another instance left (its participant's lease ran out: killed or stopped, or it stopped
  // cleanly): if it owned a group, this one may own it now; every group's health goes out at
  // once, and every 100 ms for a second after (a subscriber drops the old owner when its own
  // lease check fires, which may be a little after ours; a sample before that is not taken).
  LivelinessChangedStatus live;
  SubscriptionMatchedStatus matched;
  bool lost = false;
  if (reader_->get_liveliness_changed_status(live) == ReturnCode_t::RETCODE_OK && live.not_alive_count_change > 0) lost = true;
  if (reader_->get_subscription_matched_status(matched) == ReturnCode_t::RETCODE_OK && matched.current_count_change < 0) lost = true;
  if (lost) {
    republish_at_ns_.clear();
    republish_soon(now_ns, engine, 100, 10);
  }
  for (auto it = republish_at_ns_.begin(); it != republish_at_ns_.end();) {
    if (now_ns < *it) {
      ++it;
      continue;
    }
    engine.republish_health();
    it = republish_at_ns_.erase(it);
  }

  if (held_ && warm(now_ns, engine)) {
    held_ = false;
    engine.republish_health();
    out.logs.push_back({LogLevel::info, fmt::format("outputs on (ownership strength {}): the strongest live instance owns each group",
                                                    cfg_.ownership_strength)});
  }
}

}  // namespace fdi::service
