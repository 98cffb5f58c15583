#pragma once
// The generated type supports (fastddsgen 2.x) catch only fastcdr's NotEnoughMemoryException
// in deserialize(); a payload with a bad encapsulation header or a string longer than its
// bound makes fastcdr throw BadParamException, which Fast DDS 2.9 does not catch either
// (DataReaderImpl's ReadTakeCommand calls deserialize() bare): one malformed sample from any
// writer on the domain would end the reading process in std::terminate. Every type support the
// tools register (domain.cpp) is wrapped in Guarded: a payload that does not decode returns
// false, and Fast DDS drops that sample and goes on with the next (found by tests/fuzz, cdr;
// regression: tests/fuzz/regressions/cdr/). Each such payload is counted once (`undecodable`),
// so that the service can report it (health's rejected.undecodable).
//
// Once: Fast DDS 2.9.1's reader decodes each received change twice when the writer sent no key
// hash (Fast DDS's and Cyclone DDS's writers send none): into its history's key object, made
// by createData(), to find the instance, then into the caller's sample at take. A payload that
// fails the first time is counted there and remembered by its buffer; its failing take is then
// not counted again. A payload only taken (a writer that sent the key hash) counts at the take.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <set>

namespace fdi::dds {

template <class PubSubType>
class Guarded final : public PubSubType {
 public:
  /// `undecodable`: counts the payloads that did not decode (may be null; must outlive this).
  explicit Guarded(std::atomic<std::uint64_t>* undecodable = nullptr) : undecodable_(undecodable) {}

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);  // false: fastcdr's NotEnoughMemoryException
    } catch (const eprosima::fastcdr::exception::Exception&) {
      ok = false;
    }
    if (!ok && undecodable_) count_failure(payload->data, data);
    return ok;
  }
  void* createData() override {
    void* d = PubSubType::createData();
    std::lock_guard<std::mutex> lock(mu_);
    created_.insert(d);
    return d;
  }
  void deleteData(void* d) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      created_.erase(d);
    }
    PubSubType::deleteData(d);
  }

 private:
  static constexpr std::size_t kRemembered = 256;  // changes counted at reception, not yet taken

  void count_failure(const void* buffer, const void* into) {
    std::lock_guard<std::mutex> lock(mu_);
    if (created_.count(into)) {  // Fast DDS finding the instance of a change it just received
      counted_.push_back(buffer);
      if (counted_.size() > kRemembered) counted_.pop_front();
      undecodable_->fetch_add(1);
      return;
    }
    const auto it = std::find(counted_.begin(), counted_.end(), buffer);
    if (it != counted_.end()) {  // the same change, taken now: counted at its reception
      counted_.erase(it);
      return;
    }
    undecodable_->fetch_add(1);
  }

  std::atomic<std::uint64_t>* undecodable_;
  std::mutex mu_;
  std::set<const void*> created_;     // the objects createData() made (a reader history's key object)
  std::deque<const void*> counted_;   // payload buffers counted at reception
};

}  // namespace fdi::dds
