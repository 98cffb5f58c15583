#pragma once
// The generated type supports (fastddsgen 2.x) catch only fastcdr's NotEnoughMemoryException
// in deserialize(); a payload with a bad encapsulation header or a string longer than its
// bound makes fastcdr throw BadParamException, which Fast DDS 2.9 does not catch either
// (DataReaderImpl's ReadTakeCommand calls deserialize() bare): one malformed sample from any
// writer on the domain would end the reading process in std::terminate. Every type support the
// tools register (domain.cpp) is wrapped in Guarded: a payload that does not decode returns
// false, and Fast DDS drops that sample and goes on with the next (found by tests/fuzz, cdr;
// regression: tests/fuzz/regressions/cdr/).
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace fdi::dds {

template <class PubSubType>
class Guarded final : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace fdi::dds
