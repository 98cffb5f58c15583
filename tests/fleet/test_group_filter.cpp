// The fleet's content filter on group_id (service/dds/group_filter.hpp): the expression, its
// parsing, the group_id read from a serialized sample, and the filter Fast DDS runs (through a
// real participant on domain 111: no traffic).
#include <catch2/catch.hpp>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/dds/domain.hpp"
#include "fdiPubSubTypes.h"
#include "fdi/dds/group_filter.hpp"

using fdi::dds::group_filter_expression;
using fdi::dds::parse_group_filter_expression;
using fdi::dds::payload_group_id;

namespace {
eprosima::fastrtps::rtps::SerializedPayload_t serialized_sample(const std::string& group) {
  fdi::msg::Sample s;
  s.group_id(group);
  s.channel_id(3);
  s.epoch(77);
  s.value(0.5);
  fdi::msg::SamplePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  REQUIRE(type.serialize(&s, &payload));
  return payload;
}
eprosima::fastrtps::rtps::SerializedPayload_t serialized_unit_sample(const std::string& group) {
  fdi::msg::UnitSample s;
  s.group_id(group);
  s.unit_id(1);
  fdi::msg::UnitSamplePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  REQUIRE(type.serialize(&s, &payload));
  return payload;
}
}  // namespace

TEST_CASE("group filter expression: the ids by commas, and back", "[fleet]") {
  CHECK(group_filter_expression({"veh001"}) == "veh001");
  CHECK(group_filter_expression({"gyro", "accel", "a_b-9"}) == "gyro,accel,a_b-9");
  CHECK(parse_group_filter_expression("gyro,accel,a_b-9") == std::vector<std::string>{"gyro", "accel", "a_b-9"});
  std::vector<std::string> many;
  for (int i = 0; i < 500; ++i) many.push_back("veh" + std::to_string(1000 + i));
  CHECK(parse_group_filter_expression(group_filter_expression(many)) == many);  // no 100-parameter limit
  CHECK_THROWS_AS(group_filter_expression({}), std::invalid_argument);
  CHECK_THROWS_AS(group_filter_expression({"a'b"}), std::invalid_argument);
  CHECK_THROWS_AS(group_filter_expression({"a,b"}), std::invalid_argument);
  CHECK_THROWS_AS(group_filter_expression({std::string(32, 'x')}), std::invalid_argument);
  CHECK_THROWS_AS(parse_group_filter_expression(""), std::invalid_argument);
  CHECK_THROWS_AS(parse_group_filter_expression("a,,b"), std::invalid_argument);
  CHECK_THROWS_AS(parse_group_filter_expression("a,"), std::invalid_argument);
}

TEST_CASE("group filter: group_id read from serialized samples, either byte order", "[fleet]") {
  std::string id;
  auto p = serialized_sample("veh042");
  REQUIRE(payload_group_id(p.data, p.length, id));
  CHECK(id == "veh042");
  auto u = serialized_unit_sample(std::string(31, 'z'));
  REQUIRE(payload_group_id(u.data, u.length, id));
  CHECK(id == std::string(31, 'z'));
  // big endian, written by hand: encapsulation CDR_BE, length 4 ("abc" and its NUL)
  const unsigned char be[] = {0, 0, 0, 0, 0, 0, 0, 4, 'a', 'b', 'c', 0};
  REQUIRE(payload_group_id(be, sizeof be, id));
  CHECK(id == "abc");
  CHECK_FALSE(payload_group_id(be, 11, id));   // cut before the NUL
  CHECK_FALSE(payload_group_id(be, 7, id));    // no length
  CHECK_FALSE(payload_group_id(nullptr, 0, id));
  const unsigned char no_nul[] = {0, 0, 0, 0, 0, 0, 0, 3, 'a', 'b', 'c', 'd'};
  CHECK_FALSE(payload_group_id(no_nul, sizeof no_nul, id));
  const unsigned char too_long[] = {0, 1, 0, 0, 40, 0, 0, 0, 'a'};
  CHECK_FALSE(payload_group_id(too_long, sizeof too_long, id));
  const unsigned char pl_cdr[] = {0, 2, 0, 0, 4, 0, 0, 0, 'a', 'b', 'c', 0};  // a mutable type's encoding: not ours
  CHECK_FALSE(payload_group_id(pl_cdr, sizeof pl_cdr, id));
}

TEST_CASE("group filter: Fast DDS's filter passes the listed groups only, for 150 groups", "[fleet]") {
  using namespace eprosima::fastdds::dds;
  fdi::dds::Domain domain(111, "fleet-unit");
  std::vector<std::string> ids;
  for (int i = 1; i <= 150; ++i) ids.push_back("veh" + std::to_string(100 + i));
  DataReader* reader = domain.make_sample_reader(fdi::dds::SampleQos{}, nullptr, StatusMask::none(), ids);
  REQUIRE(reader != nullptr);
  const auto* cft = dynamic_cast<const ContentFilteredTopic*>(reader->get_topicdescription());
  REQUIRE(cft != nullptr);
  CHECK(cft->get_filter_expression() == group_filter_expression(ids));
  IContentFilterFactory* factory = domain.participant().lookup_content_filter_factory(fdi::dds::kGroupFilterClass);
  REQUIRE(factory != nullptr);
  IContentFilter* filter = nullptr;
  LoanableSequence<const char*> no_parameters;
  REQUIRE(factory->create_content_filter(fdi::dds::kGroupFilterClass, "fdi::msg::Sample", nullptr, cft->get_filter_expression().c_str(),
                                         no_parameters, filter) == ReturnCode_t::RETCODE_OK);
  REQUIRE(filter != nullptr);
  IContentFilter::FilterSampleInfo info;
  const eprosima::fastrtps::rtps::GUID_t guid;
  CHECK(filter->evaluate(serialized_sample("veh101"), info, guid));
  CHECK(filter->evaluate(serialized_sample("veh250"), info, guid));
  CHECK(filter->evaluate(serialized_unit_sample("veh180"), info, guid));
  CHECK_FALSE(filter->evaluate(serialized_sample("veh251"), info, guid));
  CHECK_FALSE(filter->evaluate(serialized_sample("veh10"), info, guid));
  CHECK_FALSE(filter->evaluate(serialized_sample("gyro"), info, guid));
  CHECK(factory->delete_content_filter(fdi::dds::kGroupFilterClass, filter) == ReturnCode_t::RETCODE_OK);
  // a second filtered reader in the same participant (the unit samples' or another): its own topic
  CHECK(domain.make_unit_sample_reader(fdi::dds::SampleQos{}, nullptr, StatusMask::none(), {"veh101"}) != nullptr);
  CHECK(domain.make_sample_reader(fdi::dds::SampleQos{}, nullptr, StatusMask::none()) != nullptr);  // and an unfiltered one
  CHECK_THROWS_AS(domain.make_sample_reader(fdi::dds::SampleQos{}, nullptr, StatusMask::none(), {"bad id"}), std::invalid_argument);
}
