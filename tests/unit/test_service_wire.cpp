// The wire library's names of the IDL enumerators are the core's (the monitor links no core).
#include <catch2/catch.hpp>

#include <string>

#include "convert.hpp"
#include "wire.hpp"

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
