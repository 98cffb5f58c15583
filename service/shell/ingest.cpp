#include "ingest.hpp"

#include "fdi/model/fnv1a.hpp"

#include <algorithm>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "fdi/dds/convert.hpp"
#include "fdiPubSubTypes.h"
#include "ros2_msgsPubSubTypes.h"

namespace fdi::service {

using namespace eprosima::fastdds::dds;

namespace {
/// A stable id of a sample's source (Event::source): FNV-1a of the GUID prefix of its
/// publication handle, i.e. of the writing participant, never 0 (0 means unknown). The
/// participant, not the writer: the writers of one process (fdi-sim's per-channel and
/// per-unit ones) are one source, so their repeats stay duplicates.
std::uint64_t source_id(const InstanceHandle_t& writer) {
  const std::uint64_t h = fnv1a64(writer.value, 12);  // the GUID's prefix (the entity id, 4 bytes, left out)
  return h == 0 ? 1 : h;
}
}  // namespace

Ingest::Ingest(dds::Domain& domain, std::vector<std::string> group_ids, const dds::SampleQos& q, std::vector<UnitLayout> units,
               bool filter_groups, std::vector<GroupInput> inputs)
    : domain_(domain),
      ids_(std::move(group_ids)),
      units_(std::move(units)),
      inputs_(std::move(inputs)),
      qos_(q),
      known_(ids_.size() * kMaxChannels),
      last_arrival_ns_(new std::atomic<std::int64_t>[ids_.size() * kMaxChannels]) {
  units_.resize(ids_.size());
  inputs_.resize(ids_.size());
  for (std::size_t i = 0; i < ids_.size() * kMaxChannels; ++i) last_arrival_ns_[i].store(0);
  const std::vector<std::string> only = filter_groups ? ids_ : std::vector<std::string>{};
  reader_.store(domain.make_sample_reader(q, this, StatusMask::all(), only));
  unit_reader_.store(domain.make_unit_sample_reader(q, this, StatusMask::all(), only));
  // ROS 2 IMU drivers' topics: made without a listener, then listened to once all exist (the
  // callbacks look readers up in ros2_, which no longer changes then)
  for (std::size_t g = 0; g < inputs_.size(); ++g)
    for (std::size_t u = 0; u < inputs_[g].ros2_imu_topics.size(); ++u) {
      const std::string& t = inputs_[g].ros2_imu_topics[u];
      if (t.empty()) continue;
      const std::string dds_topic = dds::ros2_dds_topic(t);
      auto src = std::find_if(ros2_.begin(), ros2_.end(), [&](const Ros2Source& s) { return s.topic == dds_topic; });
      if (src == ros2_.end()) {  // one reader per topic (the config gave the groups reading it one QoS)
        ros2_.push_back({domain.make_ros2_imu_reader(t, inputs_[g].ros2_reliable, nullptr, StatusMask::none()), {}, dds_topic});
        src = ros2_.end() - 1;
      }
      src->targets.push_back({static_cast<int>(g), static_cast<int>(u)});
      spdlog::info("group {}: unit {} read from sensor_msgs/msg/Imu on {} ({}; {} QoS, header.stamp as its time)", ids_[g], u + 1, dds_topic,
                   inputs_[g].angular_rate ? "angular_velocity" : "linear_acceleration",
                   inputs_[g].ros2_reliable ? "ROS 2's default" : "ROS 2's sensor-data");
    }
  ros2_ready_.store(true);
  for (const Ros2Source& src : ros2_) src.reader->set_listener(this, StatusMask::all());
  if (filter_groups)
    spdlog::info("receiving only the {} group(s) of the config (content filter on group_id)", ids_.size());
  else
    spdlog::info("group_filter off: every group's samples are received, the others counted as unknown_group");
}

Ingest::~Ingest() {
  // the listener pushes into queue_: retired before it goes (Domain::retire)
  for (Ros2Source& src : ros2_) dds::Domain::retire({src.reader});
  dds::Domain::retire({unit_reader_.exchange(nullptr), reader_.exchange(nullptr)});
}

const Ingest::Ros2Source* Ingest::ros2_source(DataReader* reader) const {
  if (!ros2_ready_.load()) return nullptr;
  for (const Ros2Source& src : ros2_)
    if (src.reader == reader) return &src;
  return nullptr;
}

Ingest::Topic Ingest::topic_of(DataReader* reader) const {
  if (reader == unit_reader_.load()) return kUnit;
  if (ros2_source(reader)) return kRos2Imu;
  return kChannel;
}

IngestCounters Ingest::counters() const {
  IngestCounters c;
  c.unknown_group = unknown_group_.load();
  c.overrun = queue_.overrun();
  c.undecodable = domain_.undecodable_samples();
  std::lock_guard<std::mutex> lock(name_mu_);
  c.last_unknown_group = last_unknown_;
  return c;
}

int Ingest::group_index(const std::string& id) const {
  for (std::size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] == id) return static_cast<int>(i);
  return -1;
}

const char* Ingest::topic_name(DataReader* reader) const {
  if (const Ros2Source* src = ros2_source(reader)) return src->topic.c_str();
  return reader == unit_reader_.load() ? dds::kUnitSampleTopic : dds::kSampleTopic;
}

void Ingest::count_unknown_group(const std::string& id) {
  unknown_group_.fetch_add(1);
  std::lock_guard<std::mutex> lock(name_mu_);
  last_unknown_ = id;
}

void Ingest::on_data_available(DataReader* reader) {
  std::vector<Event> got;
  if (reader == unit_reader_.load()) take_unit_samples(reader, got);
  else if (const Ros2Source* src = ros2_source(reader)) take_ros2_imu(reader, *src, got);
  else take_samples(reader, got);
  queue_.push(got);
}

void Ingest::take_samples(DataReader* reader, std::vector<Event>& got) {
  fdi::msg::Sample s;
  SampleInfo info;
  while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) {  // no data: an instance's writer disposed or unregistered it (it left)
      if (info.instance_state != ALIVE_INSTANCE_STATE) writer_left(reader, info.publication_handle, &info.instance_handle);
      continue;
    }
    const int gi = group_index(s.group_id().to_string());
    if (gi < 0) {
      count_unknown_group(s.group_id().to_string());
      continue;
    }
    Event e;
    e.group = gi;
    e.channel = s.channel_id();
    e.epoch = s.epoch();
    e.value = s.value();
    e.timestamp_ns = s.timestamp_ns();
    e.arrival_ns = dds::steady_ns();
    e.source = source_id(info.publication_handle);
    remember(kChannel, info.instance_handle, info.publication_handle, {gi, e.channel, 1}, e.arrival_ns);
    got.push_back(e);
  }
}

void Ingest::take_unit_samples(DataReader* reader, std::vector<Event>& got) {
  fdi::msg::UnitSample s;
  SampleInfo info;
  while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) {  // no data: an instance's writer disposed or unregistered it (it left)
      if (info.instance_state != ALIVE_INSTANCE_STATE) writer_left(reader, info.publication_handle, &info.instance_handle);
      continue;
    }
    const int gi = group_index(s.group_id().to_string());
    if (gi < 0) {
      count_unknown_group(s.group_id().to_string());
      continue;
    }
    const std::int64_t now = dds::steady_ns();
    const UnitLayout& layout = units_[static_cast<std::size_t>(gi)];
    const std::size_t first = got.size();
    if (inputs_[static_cast<std::size_t>(gi)].stamped) {  // placed by its timestamp, not its epoch
      Event e;
      e.kind = Event::Kind::unit_sample;
      e.group = gi;
      e.channel = s.unit_id();
      e.unit_values = s.value();
      e.timestamp_ns = s.timestamp_ns();
      e.stamp_clock_ns = dds::wall_ns();
      e.arrival_ns = now;
      got.push_back(e);
    } else {
      append_unit_events(gi, layout, s.unit_id(), s.epoch(), s.value(), s.timestamp_ns(), now, got);
    }
    const std::uint64_t source = source_id(info.publication_handle);
    for (std::size_t i = first; i < got.size(); ++i) got[i].source = source;
    if (s.unit_id() < layout.size()) remember(kUnit, info.instance_handle, info.publication_handle, {gi, layout[s.unit_id()], 3}, now);
  }
}

void Ingest::take_ros2_imu(DataReader* reader, const Ros2Source& src, std::vector<Event>& got) {
  sensor_msgs::msg::dds_::Imu_ m;
  SampleInfo info;
  while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) {  // keyless: its writer unregistered the one instance (it left)
      if (info.instance_state != ALIVE_INSTANCE_STATE) writer_left(reader, info.publication_handle, nullptr);
      continue;
    }
    Event e;
    e.kind = Event::Kind::unit_sample;
    e.timestamp_ns = dds::ros_time_ns(m.header().stamp());
    e.stamp_clock_ns = dds::wall_ns();
    e.arrival_ns = dds::steady_ns();
    e.source = source_id(info.publication_handle);
    for (const Ros2Target& t : src.targets) {  // the gyro unit's angular_velocity, the accelerometer unit's linear_acceleration
      const auto g = static_cast<std::size_t>(t.group);
      if (!dds::gives(m, inputs_[g].angular_rate)) continue;  // a field the driver marks as not given (REP 145)
      e.group = t.group;
      e.channel = t.unit;
      e.unit_values = dds::unit_values_of(m, inputs_[g].angular_rate);
      if (static_cast<std::size_t>(t.unit) < units_[g].size())
        remember(kRos2Imu, info.instance_handle, info.publication_handle, {t.group, units_[g][static_cast<std::size_t>(t.unit)], 3},
                 e.arrival_ns);
      got.push_back(e);
    }
  }
}

void Ingest::on_requested_deadline_missed(DataReader* reader, const RequestedDeadlineMissedStatus& status) {
  Span span;
  {
    std::lock_guard<std::mutex> lock(handle_mu_);
    const auto& instances = instances_[topic_of(reader)];
    auto it = instances.find(status.last_instance_handle);
    if (it == instances.end()) return;
    span = it->second;
  }
  const std::string& id = ids_[static_cast<std::size_t>(span.group)];
  for (int c = span.first; c < span.first + span.count; ++c) {
    const std::int64_t last = last_arrival_ns_[static_cast<std::size_t>(span.group) * kMaxChannels + static_cast<std::size_t>(c)].load();
    if (!believable_loss(reason::lost_timeout, last != 0, last, dds::steady_ns(), qos_.deadline_ms * 1'000'000)) {
      spurious_.fetch_add(1);
      spdlog::debug("{} deadline miss for group {} channel_id {} dropped: heard from within half the deadline (total {})",
                    topic_name(reader), id, c, status.total_count);
      continue;
    }
    spdlog::debug("{} deadline missed: group {} channel_id {} (total {})", topic_name(reader), id, c, status.total_count);
    push_lost(span.group, c, reason::lost_timeout);
  }
}

void Ingest::on_liveliness_changed(DataReader* reader, const LivelinessChangedStatus& status) {
  if (status.not_alive_count_change <= 0) return;
  std::set<std::pair<int, int>> chans;
  {
    std::lock_guard<std::mutex> lock(handle_mu_);
    auto it = writers_.find(status.last_publication_handle);
    if (it == writers_.end()) return;
    chans = it->second;
  }
  // a writer of another implementation that left cleanly may end here, after its lease: Fast
  // DDS 2.9.1 did not act on Cyclone DDS 0.10's dispose/unregister (tests/latejoin/writer_leaves.sh)
  lose_writer_channels(reader, chans, "is not alive (its liveliness lease ran out)");
}

void Ingest::on_requested_incompatible_qos(DataReader* reader, const RequestedIncompatibleQosStatus& status) {
  spdlog::error("a writer of {} has incompatible QoS (policy id {}): its deadline must be <= {} ms and its "
                "liveliness lease <= {} ms", topic_name(reader), status.last_policy_id, qos_.deadline_ms, qos_.liveliness_lease_ms);
}

void Ingest::on_subscription_matched(DataReader* reader, const SubscriptionMatchedStatus& status) {
  spdlog::info("writers of {} matched: {} (change {:+d})", topic_name(reader), status.current_count, status.current_count_change);
  // A writer deleted cleanly is unmatched at once (a killed one only after its lease): its
  // channels are lost now, logged as its leaving, not later as a missed deadline.
  if (status.current_count_change < 0) writer_left(reader, status.last_publication_handle, nullptr);
}

void Ingest::writer_left(DataReader* reader, const InstanceHandle_t& writer, const InstanceHandle_t* instance) {
  std::set<std::pair<int, int>> chans;
  {
    std::lock_guard<std::mutex> lock(handle_mu_);
    auto w = writers_.find(writer);  // the channels it is the latest writer of
    if (w == writers_.end()) return;
    if (instance) {
      const auto& instances = instances_[topic_of(reader)];
      auto it = instances.find(*instance);
      if (it == instances.end()) return;
      for (int c = it->second.first; c < it->second.first + it->second.count; ++c)
        if (w->second.erase({it->second.group, c})) chans.emplace(it->second.group, c);
    } else {
      chans = std::move(w->second);
      writers_.erase(w);
    }
  }
  lose_writer_channels(reader, chans, instance ? "left (it disposed or unregistered its instance)" : "left (unmatched)");
}

void Ingest::lose_writer_channels(DataReader* reader, const std::set<std::pair<int, int>>& chans, const char* what) {
  std::string list;
  for (const auto& [g, c] : chans) {
    list += (list.empty() ? "" : ", ") + ids_[static_cast<std::size_t>(g)] + " channel_id " + std::to_string(c);
    push_lost(g, c, reason::writer_gone);
  }
  if (!list.empty()) spdlog::info("a writer of {} {}: {} lost", topic_name(reader), what, list);
}

/// Maps instance and writer handles to channels for the deadline/liveliness callbacks. Per
/// sample this costs one 16-byte compare per channel; the maps are touched only when
/// something is new.
void Ingest::remember(Topic topic, const InstanceHandle_t& inst, const InstanceHandle_t& writer, Span span, std::int64_t arrival_ns) {
  if (span.first < 0 || span.first + span.count > kMaxChannels) return;
  bool news = false;
  std::vector<std::pair<int, InstanceHandle_t>> taken;  // channels another writer wrote last: (channel, that writer)
  for (int c = span.first; c < span.first + span.count; ++c) {
    const std::size_t slot = static_cast<std::size_t>(span.group) * kMaxChannels + static_cast<std::size_t>(c);
    last_arrival_ns_[slot].store(arrival_ns);
    Known& k = known_[slot];
    if (k.seen && std::memcmp(k.writer.value, writer.value, sizeof(writer.value)) == 0) continue;
    if (k.seen) taken.emplace_back(c, k.writer);
    k.seen = true;
    k.writer = writer;
    news = true;
  }
  if (!news) return;
  std::lock_guard<std::mutex> lock(handle_mu_);
  // writers_ holds each channel under its latest writer only: a dead writer unmatched after its
  // lease (a killed simulator, restarted since) takes no channel a newer writer feeds.
  for (const auto& [c, before] : taken)
    if (auto it = writers_.find(before); it != writers_.end()) it->second.erase({span.group, c});
  auto& instances = instances_[topic];
  if (instances.size() < 4096) instances.emplace(inst, span);
  auto& set = writers_[writer];
  for (int c = span.first; c < span.first + span.count; ++c)
    if (set.size() < 4096) set.emplace(span.group, c);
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
