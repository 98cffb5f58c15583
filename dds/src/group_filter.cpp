#include "fdi/dds/group_filter.hpp"

#include <fastdds/dds/topic/IContentFilterFactory.hpp>

#include "fdi/config/wire_group.hpp"

#include <stdexcept>
#include <unordered_set>

namespace fdi::dds {

using namespace eprosima::fastdds::dds;

namespace {

// Fast DDS's interfaces have no virtual destructor; their objects are deleted here as what they are.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class GroupFilter final : public IContentFilter {
 public:
  explicit GroupFilter(const std::vector<std::string>& ids) : ids_(ids.begin(), ids.end()) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    std::string id;
    return payload_group_id(payload.data, payload.length, id) && ids_.count(id) > 0;
  }

 private:
  std::unordered_set<std::string> ids_;
};

class GroupFilterFactory final : public IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char*, const TopicDataType*, const char* filter_expression,
                                     const ParameterSeq&, IContentFilter*& filter_instance) override {
    if (filter_expression == nullptr) return filter_instance ? ReturnCode_t::RETCODE_OK : ReturnCode_t::RETCODE_BAD_PARAMETER;
    try {
      auto* made = new GroupFilter(parse_group_filter_expression(filter_expression));
      delete static_cast<GroupFilter*>(filter_instance);
      filter_instance = made;
      return ReturnCode_t::RETCODE_OK;
    } catch (const std::invalid_argument&) {
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
  }
  ReturnCode_t delete_content_filter(const char*, IContentFilter* filter_instance) override {
    delete static_cast<GroupFilter*>(filter_instance);
    return ReturnCode_t::RETCODE_OK;
  }
};

#pragma GCC diagnostic pop

/// One factory for the process: Fast DDS keeps a pointer to it in every participant that
/// registered it, so it lives until exit.
GroupFilterFactory& factory() {
  static GroupFilterFactory f;
  return f;
}

}  // namespace

std::string group_filter_expression(const std::vector<std::string>& ids) {
  if (ids.empty()) throw std::invalid_argument("a group filter needs at least one group id");
  std::string out;
  for (const auto& id : ids) {
    if (!config::is_group_id(id)) throw std::invalid_argument("'" + id + "' is not a group id (1 to 31 letters, digits, '_' or '-')");
    out += (out.empty() ? "" : ",") + id;
  }
  return out;
}

std::vector<std::string> parse_group_filter_expression(const std::string& expression) {
  std::vector<std::string> ids;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = expression.find(',', start);
    const std::string id = expression.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!config::is_group_id(id)) throw std::invalid_argument("'" + id + "' is not a group id in the filter '" + expression + "'");
    ids.push_back(id);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return ids;
}

bool payload_group_id(const unsigned char* data, std::size_t length, std::string& id) {
  if (data == nullptr || length < 8 || data[0] != 0 || data[1] > 1) return false;  // CDR_BE (0) or CDR_LE (1)
  const bool little = data[1] == 1;
  const std::uint32_t n = little ? (std::uint32_t{data[4]} | std::uint32_t{data[5]} << 8 | std::uint32_t{data[6]} << 16 | std::uint32_t{data[7]} << 24)
                                 : (std::uint32_t{data[7]} | std::uint32_t{data[6]} << 8 | std::uint32_t{data[5]} << 16 | std::uint32_t{data[4]} << 24);
  if (n == 0 || n > 32 || length - 8 < n || data[8 + n - 1] != 0) return false;  // string<31>: up to 31 characters and the NUL
  id.assign(reinterpret_cast<const char*>(data + 8), n - 1);
  return true;
}

ContentFilteredTopic* make_group_filtered_topic(DomainParticipant& participant, Topic* related, const std::string& name,
                                                const std::vector<std::string>& ids) {
  const std::string expression = group_filter_expression(ids);
  if (participant.lookup_content_filter_factory(kGroupFilterClass) == nullptr &&
      participant.register_content_filter_factory(kGroupFilterClass, &factory()) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(std::string("cannot register the DDS content filter ") + kGroupFilterClass);
  ContentFilteredTopic* t = participant.create_contentfilteredtopic(name, related, expression, {}, kGroupFilterClass);
  if (!t) throw std::runtime_error("cannot create the DDS content-filtered topic " + name + " (" + std::to_string(ids.size()) + " group ids)");
  return t;
}

}  // namespace fdi::dds
