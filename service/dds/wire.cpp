#include "dds_common.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>

namespace fdi::dds {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {
Duration_t ms(long v) { return Duration_t(static_cast<double>(v) / 1000.0); }

// Fast DDS defaults to 10 instances per reader/writer; every channel of every group is an
// instance of fdi/sample (and every group one of fdi/health and fdi/recovered).
constexpr int kMaxInstances = 1024;
template <class Qos>
void limits(Qos& q, int depth) {
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = kMaxInstances * depth;
  q.resource_limits().allocated_samples = 64;
}
}  // namespace

/// RELIABLE, KEEP_LAST depth per instance, the given durability: what every topic shares.
template <class Qos>
Qos reliable_keep_last(Qos q, DurabilityQosPolicyKind durability, int depth) {
  q.reliability().kind = RELIABLE_RELIABILITY_QOS;
  q.durability().kind = durability;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  limits(q, depth);
  return q;
}

/// Samples: a deadline and an automatic liveliness lease on top.
template <class Qos>
Qos with_deadline_and_lease(Qos q, const SampleQos& s) {
  q.deadline().period = ms(s.deadline_ms);
  q.liveliness().kind = AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = ms(s.liveliness_lease_ms);
  return q;
}

DataWriterQos sample_writer_qos(const SampleQos& q) {
  DataWriterQos w = with_deadline_and_lease(reliable_keep_last(DATAWRITER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, q.depth), q);
  w.liveliness().announcement_period = ms(q.liveliness_lease_ms / 4 > 0 ? q.liveliness_lease_ms / 4 : 1);
  w.publish_mode().kind = SYNCHRONOUS_PUBLISH_MODE;
  if (q.keep_all) {
    w.history().kind = KEEP_ALL_HISTORY_QOS;  // at most `depth` unacknowledged samples per channel
    w.reliability().max_blocking_time = ms(2000);
    // ask for acks often, so that a full history frees up at once (the default period is 3 s)
    w.reliable_writer_qos().times.heartbeatPeriod = ms(10);
  }
  return w;
}

DataReaderQos sample_reader_qos(const SampleQos& q) {
  return with_deadline_and_lease(reliable_keep_last(DATAREADER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, q.depth), q);
}

DataWriterQos health_writer_qos() { return reliable_keep_last(DATAWRITER_QOS_DEFAULT, TRANSIENT_LOCAL_DURABILITY_QOS, 1); }
DataReaderQos health_reader_qos() { return reliable_keep_last(DATAREADER_QOS_DEFAULT, TRANSIENT_LOCAL_DURABILITY_QOS, 1); }
DataWriterQos recovered_writer_qos() { return reliable_keep_last(DATAWRITER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 64); }
DataReaderQos recovered_reader_qos() { return reliable_keep_last(DATAREADER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 64); }

void load_profiles() {
  static bool loaded = false;  // the mains load them early (exit 2), create_participant again
  if (loaded) return;
  DomainParticipantFactory* factory = DomainParticipantFactory::get_instance();
  // Fast DDS only logs a profiles file it cannot parse and goes on without it: a user's
  // transports or interfaces would be silently ignored. So the file is loaded here first.
  if (const char* path = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); path && *path) {
    if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
      throw std::invalid_argument(std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + path +
                                  ": not a Fast DDS XML profiles file that can be read (Fast DDS's XMLPARSER "
                                  "messages above say why)");
  }
  if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) throw std::invalid_argument("cannot load the Fast DDS XML profiles");
  loaded = true;
}

namespace {
/// Participant ids drawn when the XML profile does not fix one: 0..99 (ports 7410 + 250 domain
/// + 2 id and + 1; Fast DDS moves up to the next id if one is taken, and ids up to 119 stay
/// inside the domain's port range).
int fresh_participant_id() {
  std::random_device device;
  return std::uniform_int_distribution<int>(0, 99)(device);
}
}  // namespace

DomainParticipant* create_participant(int domain, const std::string& name) {
  DomainParticipantFactory* factory = DomainParticipantFactory::get_instance();
  // The default participant QoS of the XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE, or
  // DEFAULT_FASTRTPS_PROFILES.xml in the working directory), if any: transports, interfaces,
  // initial peers, lease and a fixed participantID are the user's to set.
  load_profiles();
  DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name);
  // Left to Fast DDS, the participant id is the lowest free one: a process restarted after a
  // crash takes the dead one's ports while its peers still hold its proxy (for the lease, 20 s
  // by default), and Fast DDS 2.9.1 then takes 1-5 s to match the new endpoints, and now and
  // then never matches them (docs/wire-contract.md, "Restarts"). A random id makes that rare.
  // Not with initial peers: Fast DDS probes only the lowest ids' ports of a peer address.
  if (qos.wire_protocol().participant_id < 0 && qos.wire_protocol().builtin.initialPeersList.empty())
    qos.wire_protocol().participant_id = fresh_participant_id();
  DomainParticipant* p = factory->create_participant(domain, qos);
  if (!p) throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain));
  return p;
}

void destroy_participant(DomainParticipant* p) {
  if (!p) return;
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
}

fdi::msg::Quantity to_msg(config::Quantity q) {
  return q == config::Quantity::angular_rate ? fdi::msg::ANGULAR_RATE_DEG_S : fdi::msg::SPECIFIC_FORCE_M_S2;
}

fdi::msg::GroupState to_msg(GroupState s) { return static_cast<fdi::msg::GroupState>(s); }
fdi::msg::ChannelState to_msg(ChannelState s) { return static_cast<fdi::msg::ChannelState>(s); }

// The IDL's enumerators are the core's, in the same order (checked at build time): the names
// come from the core, once.
static_assert(fdi::msg::NOMINAL == static_cast<int>(GroupState::nominal) &&
              fdi::msg::FAULT_DETECTED == static_cast<int>(GroupState::fault_detected) &&
              fdi::msg::ISOLATED == static_cast<int>(GroupState::isolated) &&
              fdi::msg::DEGRADED == static_cast<int>(GroupState::degraded) &&
              fdi::msg::STALE == static_cast<int>(GroupState::stale));
static_assert(fdi::msg::CHANNEL_OK == static_cast<int>(ChannelState::ok) &&
              fdi::msg::CHANNEL_SUSPECT == static_cast<int>(ChannelState::suspect) &&
              fdi::msg::CHANNEL_ISOLATED == static_cast<int>(ChannelState::isolated) &&
              fdi::msg::CHANNEL_STALE == static_cast<int>(ChannelState::stale));
static_assert(fdi::msg::FAULT_NONE == static_cast<int>(FaultClass::none) &&
              fdi::msg::FAULT_STEP == static_cast<int>(FaultClass::step) &&
              fdi::msg::FAULT_RAMP == static_cast<int>(FaultClass::ramp) &&
              fdi::msg::FAULT_STUCK == static_cast<int>(FaultClass::stuck) &&
              fdi::msg::FAULT_SPIKE == static_cast<int>(FaultClass::spike) &&
              fdi::msg::FAULT_NOISE_INCREASE == static_cast<int>(FaultClass::noise_increase));
const char* to_string(fdi::msg::FaultClass c) { return fdi::to_string(static_cast<FaultClass>(c)); }
const char* to_string(fdi::msg::GroupState s) { return fdi::to_string(static_cast<GroupState>(s)); }
const char* to_string(fdi::msg::ChannelState s) { return fdi::to_string(static_cast<ChannelState>(s)); }

const char* to_string(fdi::msg::Quantity q) {
  return q == fdi::msg::ANGULAR_RATE_DEG_S ? "angular_rate_deg_s" : "specific_force_m_s2";
}

void fill_health(fdi::msg::Health& m, const std::string& group_id, config::Quantity q, const GroupHealth& h,
                 std::uint64_t unknown_group, std::uint64_t seq) {
  m.group_id(group_id);
  m.message_seq(seq);
  m.timestamp_ns(wall_ns());
  m.state(to_msg(h.state));
  m.quantity(to_msg(q));
  m.statistic(h.statistic);
  m.threshold(h.threshold);
  m.can_detect(h.can_detect);
  m.isolated_channel(static_cast<std::int16_t>(h.isolated_channel));
  std::vector<std::uint16_t> iso;
  for (int c : h.isolated_channels) iso.push_back(static_cast<std::uint16_t>(c));
  m.isolated_channels(iso);
  m.isolation_delay_s(h.isolation_delay_s);
  m.detection_epoch(h.detection_epoch);
  m.last_epoch(h.last_epoch);
  m.strategy(h.strategy.substr(0, 31));
  m.strategy_disabled(h.strategy_disabled);
  m.strategy_error(h.strategy_error.substr(0, 127));
  std::vector<fdi::msg::ChannelStatus> chans;
  for (std::size_t c = 0; c < h.channels.size(); ++c) {
    fdi::msg::ChannelStatus cs;
    cs.channel_id(static_cast<std::uint16_t>(c));
    cs.state(to_msg(h.channels[c].state));
    cs.reason_mask(h.channels[c].reasons);
    cs.rejected_samples(h.channels[c].rejected);
    cs.last_epoch(h.channels[c].last_epoch);
    chans.push_back(cs);
  }
  m.channels(chans);
  fdi::msg::RejectCounts r;
  r.nan(h.rejected.nan);
  r.inf(h.rejected.inf);
  r.out_of_range(h.rejected.out_of_range);
  r.duplicate(h.rejected.duplicate);
  r.out_of_order(h.rejected.out_of_order);
  r.unknown_channel(h.rejected.unknown_channel);
  r.unknown_group(unknown_group);
  r.incomplete_epochs(h.rejected.incomplete_epochs);
  m.rejected(r);
  m.gdop(h.gdop);
  fdi::msg::FaultEstimate f;
  f.channel_id(static_cast<std::int16_t>(h.fault.channel));
  f.fault_class(static_cast<fdi::msg::FaultClass>(h.fault.kind));
  f.onset_epoch(h.fault.onset_epoch);
  f.onset_timestamp_ns(h.fault.onset_timestamp_ns);
  f.magnitude(h.fault.magnitude);
  f.slope_per_s(h.fault.slope_per_s);
  m.fault(f);
}

double parse_positive(const std::string& option, const std::string& text, const char* expected) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(x > 0) || !std::isfinite(x))
    throw std::invalid_argument(option + ": expected " + expected + ", got '" + text + "'");
  return x;
}

int parse_domain(const std::string& text) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < 0 || v > 232)
    throw std::invalid_argument("--domain: expected a DDS domain id from 0 to 232, got '" + text + "'");
  return static_cast<int>(v);
}

}  // namespace fdi::dds
