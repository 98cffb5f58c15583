#pragma once
// The content filter that lets a sample reader receive only the groups it serves (a sharded
// fleet). A custom Fast DDS filter class, not the DDS-SQL one, because:
//  - Fast DDS 2.9.1's DDS-SQL filter needs the type's TypeObject (fastddsgen -typeobject, not
//    generated here) and evaluates every sample through DynamicData; this one reads the first
//    CDR member (group_id, the first key of fdi::msg::Sample and UnitSample) in place;
//  - DDS-SQL takes at most 100 %n parameters per filter (ContentFilterProperty::
//    AllocationConfiguration), so 100+ groups would need literals in one long OR chain; this
//    expression is the ids separated by commas (100 ids of 6 characters: 700 bytes in discovery);
//  - a Fast DDS writer evaluates a remote reader's filter only when its own liveliness lease
//    is infinite (DataWriterImpl::enable) and the reader is unicast and not data-sharing; the
//    sample writers of the wire contract have a finite lease (a dead writer must be noticed), so
//    the filter runs at the reader either way: in the RTPS reader, as a sample arrives, before
//    it reaches the history (no listener call, no take, no instance); other DDS
//    implementations' writers see an unknown filter class and send everything, as before.
// docs/service.md, "Fleets and sharding".
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>

#include <string>
#include <vector>

namespace fdi::dds {

/// The filter class name announced in discovery.
inline constexpr const char* kGroupFilterClass = "FDI_GROUP_IDS";

/// The expression for these ids: "id1,id2,...". Throws std::invalid_argument when the list is
/// empty or an id is not a group id (1 to 31 letters, digits, '_' or '-').
std::string group_filter_expression(const std::vector<std::string>& ids);

/// The ids an expression lists (the inverse of group_filter_expression); throws
/// std::invalid_argument on an empty list, an empty or invalid id.
std::vector<std::string> parse_group_filter_expression(const std::string& expression);

/// The group_id of a serialized fdi::msg::Sample or UnitSample (CDR, either byte order: an
/// encapsulation header, then the string's length with its NUL and its characters); false when
/// the payload is too short or malformed.
bool payload_group_id(const unsigned char* data, std::size_t length, std::string& id);

/// A ContentFilteredTopic of `related` named `name` that passes only these groups' samples
/// (registers the filter class with the participant on first use). Throws std::runtime_error.
eprosima::fastdds::dds::ContentFilteredTopic* make_group_filtered_topic(eprosima::fastdds::dds::DomainParticipant& participant,
                                                                       eprosima::fastdds::dds::Topic* related, const std::string& name,
                                                                       const std::vector<std::string>& ids);

}  // namespace fdi::dds
