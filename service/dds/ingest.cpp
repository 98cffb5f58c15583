#include "ingest.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "fdiPubSubTypes.h"

namespace fdi::service {

using namespace eprosima::fastdds::dds;

Ingest::Ingest(dds::Domain& domain, std::vector<std::string> group_ids, const dds::SampleQos& q)
    : ids_(std::move(group_ids)),
      qos_(q),
      known_(ids_.size() * kMaxChannels),
      last_arrival_ns_(new std::atomic<std::int64_t>[ids_.size() * kMaxChannels]) {
  for (std::size_t i = 0; i < ids_.size() * kMaxChannels; ++i) last_arrival_ns_[i].store(0);
  reader_ = domain.make_sample_reader(q, this, StatusMask::all());
}

Ingest::~Ingest() {
  if (reader_) reader_->set_listener(nullptr);  // the reader itself goes with the Domain
}

IngestCounters Ingest::counters() const {
  IngestCounters c;
  c.unknown_group = unknown_group_.load();
  c.overrun = queue_.overrun();
  std::lock_guard<std::mutex> lock(name_mu_);
  c.last_unknown_group = last_unknown_;
  return c;
}

int Ingest::group_index(const std::string& id) const {
  for (std::size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] == id) return static_cast<int>(i);
  return -1;
}

void Ingest::on_data_available(DataReader* reader) {
  fdi::msg::Sample s;
  SampleInfo info;
  std::vector<Event> got;
  while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const int gi = group_index(s.group_id().to_string());
    if (gi < 0) {
      unknown_group_.fetch_add(1);
      std::lock_guard<std::mutex> lock(name_mu_);
      last_unknown_ = s.group_id().to_string();
      continue;
    }
    Event e;
    e.group = gi;
    e.channel = s.channel_id();
    e.epoch = s.epoch();
    e.value = s.value();
    e.timestamp_ns = s.timestamp_ns();
    e.arrival_ns = dds::steady_ns();
    remember(info.instance_handle, info.publication_handle, gi, e.channel, e.arrival_ns);
    got.push_back(e);
  }
  queue_.push(got);
}

void Ingest::on_requested_deadline_missed(DataReader*, const RequestedDeadlineMissedStatus& status) {
  std::pair<int, int> key;
  {
    std::lock_guard<std::mutex> lock(handle_mu_);
    auto it = instances_.find(status.last_instance_handle);
    if (it == instances_.end()) return;
    key = it->second;
  }
  const std::int64_t last = last_arrival_ns_[static_cast<std::size_t>(key.first) * kMaxChannels + static_cast<std::size_t>(key.second)].load();
  if (!believable_loss(reason::lost_timeout, last != 0, last, dds::steady_ns(), qos_.deadline_ms * 1'000'000)) {
    spurious_.fetch_add(1);
    spdlog::debug("deadline miss for group {} channel_id {} dropped: heard from within half the deadline (total {})",
                  ids_[static_cast<std::size_t>(key.first)], key.second, status.total_count);
    return;
  }
  spdlog::debug("deadline missed: group {} channel_id {} (total {})", ids_[static_cast<std::size_t>(key.first)], key.second,
                status.total_count);
  push_lost(key.first, key.second, reason::lost_timeout);
}

void Ingest::on_liveliness_changed(DataReader*, const LivelinessChangedStatus& status) {
  if (status.not_alive_count_change <= 0) return;
  std::set<std::pair<int, int>> chans;
  {
    std::lock_guard<std::mutex> lock(handle_mu_);
    auto it = writers_.find(status.last_publication_handle);
    if (it == writers_.end()) return;
    chans = it->second;
  }
  for (const auto& [g, c] : chans) push_lost(g, c, reason::writer_gone);
}

void Ingest::on_requested_incompatible_qos(DataReader*, const RequestedIncompatibleQosStatus& status) {
  spdlog::error("a sample writer has incompatible QoS (policy id {}): its deadline must be <= {} ms and its "
                "liveliness lease <= {} ms", status.last_policy_id, qos_.deadline_ms, qos_.liveliness_lease_ms);
}

void Ingest::on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& status) {
  spdlog::info("sample writers matched: {} (change {:+d})", status.current_count, status.current_count_change);
}

/// Maps instance and writer handles to channels for the deadline/liveliness callbacks. Per
/// sample this costs one 16-byte compare; the maps are touched only when something is new.
void Ingest::remember(const InstanceHandle_t& inst, const InstanceHandle_t& writer, int g, int c, std::int64_t arrival_ns) {
  if (c < 0 || c >= kMaxChannels) return;
  const std::size_t slot = static_cast<std::size_t>(g) * kMaxChannels + static_cast<std::size_t>(c);
  last_arrival_ns_[slot].store(arrival_ns);
  Known& k = known_[slot];
  if (k.seen && std::memcmp(k.writer.value, writer.value, sizeof(writer.value)) == 0) return;
  k.seen = true;
  k.writer = writer;
  std::lock_guard<std::mutex> lock(handle_mu_);
  if (instances_.size() < 4096) instances_.emplace(inst, std::make_pair(g, c));
  auto& set = writers_[writer];
  if (set.size() < 4096) set.emplace(g, c);
}

void Ingest::push_lost(int g, int c, std::uint32_t why) {
  Event e;
  e.kind = Event::Kind::lost;
  e.group = g;
  e.channel = c;
  e.reason = why;
  e.arrival_ns = dds::steady_ns();
  queue_.push(e);
}

}  // namespace fdi::service
