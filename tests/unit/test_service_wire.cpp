// The wire library's names of the IDL enumerators are the core's (the monitor links no core);
// the guarded type support's count of payloads that do not decode.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstring>
#include <string>

#include "fdi/dds/convert.hpp"
#include "fdiPubSubTypes.h"
#include "fdi/dds/guarded_type.hpp"
#include "fdi/dds/wire.hpp"

using namespace fdi;

TEST_CASE("the wire's enumerator names are the core's, value by value", "[service][wire]") {
  for (auto s : {GroupState::nominal, GroupState::fault_detected, GroupState::isolated, GroupState::degraded, GroupState::stale})
    CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(s))) == to_string(s));
  for (auto s : {ChannelState::ok, ChannelState::suspect, ChannelState::isolated, ChannelState::stale})
    CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(s))) == to_string(s));
  for (auto c : {FaultClass::none, FaultClass::step, FaultClass::ramp, FaultClass::stuck, FaultClass::spike, FaultClass::noise_increase})
    CHECK(std::string(fdi::dds::to_string(static_cast<fdi::msg::FaultClass>(c))) == to_string(c));
  CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(config::Quantity::angular_rate))) == "angular_rate_deg_s");
  CHECK(std::string(fdi::dds::to_string(fdi::dds::to_msg(config::Quantity::specific_force))) == "specific_force_m_s2");
}

TEST_CASE("Guarded counts a payload that does not decode once, whether Fast DDS decodes it once or twice", "[service][wire]") {
  std::atomic<std::uint64_t> undecodable{0};
  fdi::dds::Guarded<fdi::msg::SamplePubSubType> type(&undecodable);
  // a valid header and group id, then the message ends
  auto garbled = [](eprosima::fastrtps::rtps::SerializedPayload_t& p) {
    const unsigned char bytes[] = {0x00, 0x01, 0x00, 0x00, 5, 0, 0, 0, 'g', 'y', 'r', 'o', 0};
    std::memcpy(p.data, bytes, sizeof bytes);
    p.length = sizeof bytes;
  };
  eprosima::fastrtps::rtps::SerializedPayload_t a(64), b(64);
  garbled(a);
  garbled(b);
  fdi::msg::Sample taken;
  void* key_object = type.createData();  // what a reader history decodes into to find the instance

  CHECK_FALSE(type.deserialize(&a, key_object));  // received: counted
  CHECK(undecodable.load() == 1);
  CHECK_FALSE(type.deserialize(&a, &taken));      // the same change taken: not again
  CHECK(undecodable.load() == 1);
  CHECK_FALSE(type.deserialize(&b, &taken));      // only taken (its writer sent the key hash): counted
  CHECK(undecodable.load() == 2);
  CHECK_FALSE(type.deserialize(&b, &taken));      // another change in b's buffer, only taken
  CHECK(undecodable.load() == 3);

  // a good sample decodes and counts nothing
  fdi::msg::Sample s;
  s.group_id("gyro");
  s.channel_id(3);
  s.value(1.5);
  eprosima::fastrtps::rtps::SerializedPayload_t good(type.getSerializedSizeProvider(&s)());
  REQUIRE(type.serialize(&s, &good));
  CHECK(type.deserialize(&good, key_object));
  CHECK(type.deserialize(&good, &taken));
  CHECK(taken.channel_id() == 3);
  CHECK(undecodable.load() == 3);
  type.deleteData(key_object);
}
