#pragma once
// The service's ingest (DDS): the fdi/sample and fdi/unit_sample readers and their listener.
// Samples become Events for the engine (a unit sample three of them, append_unit_events); the
// readers' deadline and liveliness statuses become loss Events (reason::lost_timeout,
// reason::writer_gone) of the channels the instance or writer carries, once they pass
// believable_loss (the false ones Fast DDS 2.9 reports are dropped here, counted and
// debug-logged). The listener runs on Fast DDS's threads: short, no entity creation.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <atomic>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "fdi/dds/domain.hpp"
#include "ingest_queue.hpp"

namespace fdi::service {

/// How a group's samples come in, beyond fdi/sample and fdi/unit_sample with epochs.
struct GroupInput {
  bool stamped = false;       // timing stamp: unit samples placed by their timestamps
  bool angular_rate = true;   // gyro group (else accelerometers: ROS 2's linear_acceleration)
  std::vector<std::string> ros2_imu_topics;  // per unit: a ROS 2 IMU topic ("" none; a topic may feed a unit of a gyro group and one of an accelerometer group)
  bool ros2_reliable = false;                // ROS 2's default QoS profile (else sensor-data)
};

class Ingest : public eprosima::fastdds::dds::DataReaderListener {
 public:
  static constexpr int kMaxChannels = 64;               // per group, for the handle maps
  static constexpr std::size_t kMaxQueue = 1 << 18;     // samples between listener and worker

  /// Makes the sample readers on `domain` (QoS from q: deadline, lease, depth) for these group
  /// ids; units[g] says where group g's 3-axis units are (a group without units, or past the
  /// end of `units`, counts every unit sample as unknown_channel). With filter_groups the readers
  /// receive only these groups' samples (a content filter, group_filter.hpp); without, every
  /// group's, and the others count as unknown_group.
  /// inputs[g] (missing: epochs only): a stamped group's unit samples become Event::unit_sample
  /// (placed by the engine's retimers), and its units with a ROS 2 topic are read from
  /// sensor_msgs/msg/Imu there (header.stamp their time).
  Ingest(dds::Domain& domain, std::vector<std::string> group_ids, const dds::SampleQos& q,
         std::vector<UnitLayout> units = {}, bool filter_groups = true, std::vector<GroupInput> inputs = {});
  ~Ingest() override;
  Ingest(const Ingest&) = delete;
  Ingest& operator=(const Ingest&) = delete;

  /// The worker's side: every event since the last call (waits up to `wait` for one).
  void drain(std::vector<Event>& out, std::chrono::milliseconds wait) { queue_.drain(out, wait); }
  IngestCounters counters() const;
  /// Deadline misses dropped as false (see believable_loss).
  std::uint64_t spurious_deadlines() const { return spurious_.load(); }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;

 private:
  struct HandleLess {
    bool operator()(const eprosima::fastdds::dds::InstanceHandle_t& a, const eprosima::fastdds::dds::InstanceHandle_t& b) const {
      return std::memcmp(a.value, b.value, sizeof(a.value)) < 0;
    }
  };
  struct Known {
    bool seen = false;
    eprosima::fastdds::dds::InstanceHandle_t writer;
  };
  /// The channels one instance carries: first .. first + count - 1 of group `group`.
  struct Span {
    int group = -1;
    int first = -1;
    int count = 0;
  };
  /// The two sample topics. Their instance handles are separate name spaces: the key
  /// ("gyro", 1) hashes alike as channel 1 of fdi/sample and unit 1 of fdi/unit_sample.
  enum Topic { kChannel = 0, kUnit = 1, kRos2Imu = 2 };
  /// A reader of a ROS 2 IMU topic: the units it feeds, a gyro group's (angular_velocity) and
  /// an accelerometer group's (linear_acceleration) at most.
  struct Ros2Target {
    int group = -1;
    int unit = -1;
  };
  struct Ros2Source {
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    std::vector<Ros2Target> targets;
    std::string topic;  // the DDS topic (rt/...)
  };
  const Ros2Source* ros2_source(eprosima::fastdds::dds::DataReader* reader) const;
  void take_ros2_imu(eprosima::fastdds::dds::DataReader* reader, const Ros2Source& src, std::vector<Event>& got);
  Topic topic_of(eprosima::fastdds::dds::DataReader* reader) const;
  int group_index(const std::string& id) const;
  void take_samples(eprosima::fastdds::dds::DataReader* reader, std::vector<Event>& got);
  void take_unit_samples(eprosima::fastdds::dds::DataReader* reader, std::vector<Event>& got);
  void count_unknown_group(const std::string& id);
  void remember(Topic topic, const eprosima::fastdds::dds::InstanceHandle_t& inst,
                const eprosima::fastdds::dds::InstanceHandle_t& writer, Span span, std::int64_t arrival_ns);
  void push_lost(int g, int c, std::uint32_t why);
  /// A writer left cleanly: the channels of `instance` (the writer disposed or unregistered it),
  /// or, without one, every channel `writer` wrote (it was unmatched); lost as writer_gone, logged.
  void writer_left(eprosima::fastdds::dds::DataReader* reader, const eprosima::fastdds::dds::InstanceHandle_t& writer,
                   const eprosima::fastdds::dds::InstanceHandle_t* instance);
  /// Pushes writer_gone for these (group, channel)s and logs one line: "a writer of TOPIC WHAT: ... lost".
  void lose_writer_channels(eprosima::fastdds::dds::DataReader* reader, const std::set<std::pair<int, int>>& chans,
                            const char* what);
  const char* topic_name(eprosima::fastdds::dds::DataReader* reader) const;

  const dds::Domain& domain_;  // counts the payloads that did not decode
  std::vector<std::string> ids_;
  std::vector<UnitLayout> units_;
  std::vector<GroupInput> inputs_;
  dds::SampleQos qos_;
  EventQueue queue_{kMaxQueue};
  std::vector<Known> known_;  // per (group, channel), listener's data thread only
  // per (group, channel): the steady clock of its last sample (0: never), read by the status thread
  std::unique_ptr<std::atomic<std::int64_t>[]> last_arrival_ns_;
  std::mutex handle_mu_;
  std::map<eprosima::fastdds::dds::InstanceHandle_t, Span, HandleLess> instances_[3];  // per Topic
  // writer GUID (unique) -> the (group, channel)s it is the latest writer of
  std::map<eprosima::fastdds::dds::InstanceHandle_t, std::set<std::pair<int, int>>, HandleLess> writers_;
  std::atomic<std::uint64_t> unknown_group_{0};
  std::atomic<std::uint64_t> spurious_{0};
  mutable std::mutex name_mu_;
  std::string last_unknown_;
  // last: the listener is ready when they exist (atomic: callbacks of the first may run while
  // the second is made)
  std::atomic<eprosima::fastdds::dds::DataReader*> reader_{nullptr};
  std::atomic<eprosima::fastdds::dds::DataReader*> unit_reader_{nullptr};
  // made after the two above, listened to once all exist (read-only after the constructor)
  std::vector<Ros2Source> ros2_;
  std::atomic<bool> ros2_ready_{false};
};

}  // namespace fdi::service
