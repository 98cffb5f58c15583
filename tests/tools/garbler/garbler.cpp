// fdi-garbler: a test tool (built by tests/CMakeLists.txt, never installed) that writes
// payloads on fdi/sample which are not the CDR of fdi::msg::Sample, as a writer with another
// IDL under the same type name, or a corrupted one, would. Its participant registers its own
// type under the name "fdi::msg::Sample" (keyed, so that it matches the service's readers), and
// that type serializes what --kind says:
//   truncated:      a valid header and group id, then the message ends (fastcdr runs out of
//                   bytes: the generated deserialize returns false);
//   encapsulation:  an encapsulation id no CDR has (fastcdr throws BadParamException).
// A service must drop each one and count it in health's rejected.undecodable (a group filter
// on the reader drops the second first: its group id cannot be read).
// usage: fdi-garbler --domain D --kind K [--count N] [--group G] [--wait-readers R]
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "fdi/dds/cli.hpp"
#include "fdi/dds/wire.hpp"

using namespace eprosima::fastdds::dds;
namespace fd = fdi::dds;

namespace {

struct Garbled {
  std::string kind;
  std::string group;
  std::uint16_t channel = 0;
};

void put_u32_le(std::vector<unsigned char>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

std::vector<unsigned char> bytes_of(const Garbled& g) {
  std::vector<unsigned char> b = {0x00, 0x01, 0x00, 0x00};  // CDR_LE
  if (g.kind == "encapsulation") {
    b[0] = 0x7f;
    b[1] = 0x7f;
  }
  const std::string& id = g.group;
  put_u32_le(b, static_cast<std::uint32_t>(id.size() + 1));
  b.insert(b.end(), id.begin(), id.end());
  b.push_back(0);
  if (g.kind != "truncated") {  // the rest of a Sample, for the kinds that break earlier
    while (b.size() % 2) b.push_back(0);
    b.push_back(static_cast<unsigned char>(g.channel));
    b.push_back(0);
    b.resize(b.size() + 40, 0);
  }
  return b;
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class GarbledType final : public TopicDataType {
 public:
  GarbledType() {
    setName("fdi::msg::Sample");  // the service's type name: its readers match this writer
    m_typeSize = 512;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const std::vector<unsigned char> b = bytes_of(*static_cast<Garbled*>(data));
    if (b.size() > payload->max_size) return false;
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<std::uint32_t>(b.size());
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return std::uint32_t{512}; };
  }
  void* createData() override { return new Garbled(); }
  void deleteData(void* data) override { delete static_cast<Garbled*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    const auto* g = static_cast<Garbled*>(data);
    *handle = eprosima::fastrtps::rtps::InstanceHandle_t();
    const std::string key = g->group + "/" + std::to_string(g->channel);
    for (std::size_t i = 0; i < key.size() && i < 16; ++i) handle->value[i] = static_cast<eprosima::fastrtps::rtps::octet>(key[i]);
    return true;
  }
};
#pragma GCC diagnostic pop

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  Garbled g;
  g.group = "gyro";
  g.kind = "truncated";
  int count = 1;
  int wait_readers = 1;
  int channel = 0;
  CLI::App cli{"fdi-garbler: writes undecodable payloads on fdi/sample (a test tool)"};
  fd::add_domain_option(cli, domain, "DDS domain id")->required();
  cli.add_option("--kind", g.kind, "truncated | encapsulation")
      ->check(CLI::IsMember({"truncated", "encapsulation"}));
  cli.add_option("--count", count, "payloads to write (default 1)");
  cli.add_option("--group", g.group, "group id in the payload (default gyro)");
  cli.add_option("--channel", channel, "channel id in the payload (default 0)");
  cli.add_option("--wait-readers", wait_readers, "wait for this many matched readers first (default 1)");
  CLI11_PARSE(cli, argc, argv);
  g.channel = static_cast<std::uint16_t>(channel);

  DomainParticipant* p = DomainParticipantFactory::get_instance()->create_participant(domain, PARTICIPANT_QOS_DEFAULT);
  if (!p) {
    std::cerr << "fdi-garbler: cannot create the participant\n";
    return 1;
  }
  TypeSupport type(new GarbledType());
  type.register_type(p);
  Topic* topic = p->create_topic(fd::kSampleTopic, type.get_type_name(), TOPIC_QOS_DEFAULT);
  Publisher* pub = p->create_publisher(PUBLISHER_QOS_DEFAULT);
  DataWriter* w = pub && topic ? pub->create_datawriter(topic, fd::sample_writer_qos(fd::SampleQos{})) : nullptr;
  int rc = 0;
  if (!w) {
    std::cerr << "fdi-garbler: cannot create the writer\n";
    rc = 1;
  } else {
    PublicationMatchedStatus st;
    for (int i = 0; i < 200 && (w->get_publication_matched_status(st), st.current_count < wait_readers); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (st.current_count < wait_readers) {
      std::cerr << "fdi-garbler: " << st.current_count << " reader(s) matched in 10 s, " << wait_readers << " wanted\n";
      rc = 1;
    } else {
      int written = 0;
      for (int i = 0; i < count; ++i) {
        if (w->write(&g)) ++written;  // (Fast DDS 2.9: write(void*) returns bool)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      // reliable: every payload acknowledged by the matched readers before the writer goes
      w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
      std::cout << "garbler: summary kind=" << g.kind << " written=" << written << " readers=" << st.current_count << std::endl;
      if (written != count) rc = 1;
    }
    pub->delete_datawriter(w);
  }
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
  return rc;
}
