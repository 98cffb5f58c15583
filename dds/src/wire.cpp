#include "fdi/dds/wire.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>

#include "fdi/dds/security_check.hpp"

namespace fdi::dds {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {
Duration_t ms(long v) { return Duration_t(static_cast<double>(v) / 1000.0); }

// Fast DDS defaults to 10 instances per reader/writer; every channel of every group is an
// instance of fdi/sample, every unit one of fdi/unit_sample (and every group one of
// fdi/health, fdi/recovered and fdi/calibration).
constexpr int kMaxInstances = 1024;
template <class Qos>
void limits(Qos& q, int depth) {
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = kMaxInstances * depth;
  q.resource_limits().allocated_samples = 64;
}

// Late joiners of the TRANSIENT_LOCAL outputs (health, calibration) get the stored sample only
// after a writer heartbeat that they receive once they know the writer: the writer's first one
// often arrives before the reader has discovered it and is dropped, and Fast DDS's default
// period then left the reader waiting up to 3 s (measured: docs/wire-contract.md, "Late joiners"). What it
// costs: Fast DDS sends the periodic heartbeat only while some matched reader has not
// acknowledged the history (StatefulWriter::send_periodic_heartbeat), i.e. one small message
// per 50 ms per writer while a reader is joining or a write is in flight, none when all acked.
constexpr long kLateJoinHeartbeatMs = 50;
void heartbeat_for_late_joiners(eprosima::fastdds::dds::DataWriterQos& w) {
  w.reliable_writer_qos().times.heartbeatPeriod = ms(kLateJoinHeartbeatMs);
  w.reliable_writer_qos().times.initialHeartbeatDelay = ms(5);  // the first one soon after matching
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

const char* to_string(Ownership o) { return o == Ownership::exclusive ? "exclusive" : "shared"; }

namespace {
/// The service's outputs, exclusive: one owner per group among the instances that write it
/// (Fast DDS 2.9 gives the instance to the strongest live writer; a reader drops the owner with
/// its participant, kServiceParticipantLeaseMs after a SIGKILL or a SIGSTOP, and takes the next
/// writer's samples). Shared: the instances arbitrate on fdi/standby, only the owner writes.
template <class Qos>
Qos with_ownership(Qos q, Ownership o) {
  q.ownership().kind = o == Ownership::exclusive ? EXCLUSIVE_OWNERSHIP_QOS : SHARED_OWNERSHIP_QOS;
  return q;
}
DataWriterQos owned_output(DataWriterQos w, const OutputQos& q) {
  w = with_ownership(w, q.ownership);
  if (q.ownership == Ownership::exclusive) w.ownership_strength().value = q.ownership_strength;
  return w;
}
}  // namespace

DataWriterQos ros2_sensor_data_writer_qos() {
  DataWriterQos w = DATAWRITER_QOS_DEFAULT;
  w.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;  // (a driver's; RELIABLE offered: ros2_imu_output_writer_qos)
  w.durability().kind = VOLATILE_DURABILITY_QOS;
  w.history().kind = KEEP_LAST_HISTORY_QOS;
  w.history().depth = 5;
  w.ownership().kind = SHARED_OWNERSHIP_QOS;
  return w;
}

DataWriterQos ros2_imu_output_writer_qos() {
  DataWriterQos w = ros2_sensor_data_writer_qos();
  w.reliability().kind = RELIABLE_RELIABILITY_QOS;  // matches BEST_EFFORT and RELIABLE readers
  w.reliability().max_blocking_time = Duration_t(0, 0);  // KEEP_LAST: never blocks anyway
  return w;
}

DataWriterQos ros2_state_writer_qos() {
  DataWriterQos w = reliable_keep_last(DATAWRITER_QOS_DEFAULT, TRANSIENT_LOCAL_DURABILITY_QOS, 1);
  w.ownership().kind = SHARED_OWNERSHIP_QOS;
  heartbeat_for_late_joiners(w);
  return w;
}

DataWriterQos ros2_default_writer_qos() {
  DataWriterQos w = reliable_keep_last(DATAWRITER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 10);
  w.ownership().kind = SHARED_OWNERSHIP_QOS;
  return w;
}

DataReaderQos ros2_imu_reader_qos(bool reliable) {
  DataReaderQos r = DATAREADER_QOS_DEFAULT;
  r.reliability().kind = reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
  r.durability().kind = VOLATILE_DURABILITY_QOS;
  r.history().kind = KEEP_LAST_HISTORY_QOS;
  r.history().depth = reliable ? 10 : 5;
  r.ownership().kind = SHARED_OWNERSHIP_QOS;
  return r;
}

DataWriterQos health_writer_qos(const OutputQos& q) {
  DataWriterQos w = owned_output(reliable_keep_last(DATAWRITER_QOS_DEFAULT, TRANSIENT_LOCAL_DURABILITY_QOS, 1), q);
  w.deadline().period = ms(2 * q.heartbeat_ms + q.participant_lease_ms);
  heartbeat_for_late_joiners(w);
  return w;
}
DataReaderQos health_reader_qos(Ownership o) {
  return with_ownership(reliable_keep_last(DATAREADER_QOS_DEFAULT, TRANSIENT_LOCAL_DURABILITY_QOS, 1), o);
}
DataWriterQos calibration_writer_qos(const OutputQos& q) {
  DataWriterQos w = owned_output(reliable_keep_last(DATAWRITER_QOS_DEFAULT, TRANSIENT_LOCAL_DURABILITY_QOS, 1), q);
  heartbeat_for_late_joiners(w);
  return w;
}
DataReaderQos calibration_reader_qos(Ownership o) { return health_reader_qos(o); }
DataWriterQos recovered_writer_qos(const OutputQos& q) {
  return owned_output(reliable_keep_last(DATAWRITER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 64), q);
}
DataReaderQos recovered_reader_qos(Ownership o) {
  return with_ownership(reliable_keep_last(DATAREADER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 64), o);
}
DataWriterQos standby_writer_qos(const OutputQos& q) {
  OutputQos e = q;
  e.ownership = Ownership::exclusive;
  return health_writer_qos(e);
}
DataReaderQos standby_reader_qos() { return health_reader_qos(Ownership::exclusive); }

DataWriterQos command_writer_qos() { return reliable_keep_last(DATAWRITER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 4); }
DataReaderQos command_reader_qos() { return reliable_keep_last(DATAREADER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 4); }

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

std::vector<std::pair<std::string, std::string>> security_properties(const config::SecurityConfig& s) {
  if (!s.enabled()) return {};
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", "file://" + s.identity_ca},
          {auth + "identity_certificate", "file://" + s.certificate},
          {auth + "private_key", "file://" + s.private_key},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", "file://" + s.permissions_ca},
          {access + "governance", "file://" + s.governance},
          {access + "permissions", "file://" + s.permissions},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

DomainParticipant* create_participant(int domain, const std::string& name, const config::SecurityConfig& security,
                                      DomainParticipantListener* listener, long lease_ms) {
  // A bad security file is one clear line (SecurityError) before Fast DDS logs pages about it.
  check_security(security, domain);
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
  const bool drawn = qos.wire_protocol().participant_id < 0 && qos.wire_protocol().builtin.initialPeersList.empty();
  if (drawn) qos.wire_protocol().participant_id = fresh_participant_id();
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  if (lease_ms > 0 && discovery.leaseDuration == Duration_t(20, 0)) {  // Fast DDS's default: not the profile's
    discovery.leaseDuration = ms(lease_ms);
    discovery.leaseDuration_announcementperiod = ms(lease_ms / 4);
  }
  for (const auto& [key, value] : security_properties(security)) qos.properties().properties().emplace_back(key, value);
  // The listener's mask is empty: data and status callbacks stay with each entity's own
  // listener; Fast DDS calls on_participant_discovery and on_participant_authentication anyway.
  DomainParticipant* p = factory->create_participant(domain, qos, listener, StatusMask::none());
  // Two participants of one process (fdi-bench-dds drive, the tests) draw the same id about
  // once in a hundred, and Fast DDS refuses the second ("RTPSParticipant with the same ID
  // already exists"): a new draw, a few times.
  for (int draw = 1; !p && drawn && draw < 5; ++draw) {
    qos.wire_protocol().participant_id = fresh_participant_id();
    p = factory->create_participant(domain, qos, listener, StatusMask::none());
  }
  if (!p)
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain) +
                             (security.enabled() ? " with DDS Security (" + security.source + "; Fast DDS's messages above say why)" : ""));
  return p;
}

void destroy_participant(DomainParticipant* p) {
  if (!p) return;
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
}

// Written out here so that a reader needs no FDI library; test_service_wire.cpp checks them
// against the core's to_string, enumerator by enumerator.
const char* to_string(fdi::msg::GroupState s) {
  switch (s) {
    case fdi::msg::NOMINAL: return "NOMINAL";
    case fdi::msg::FAULT_DETECTED: return "FAULT_DETECTED";
    case fdi::msg::ISOLATED: return "ISOLATED";
    case fdi::msg::DEGRADED: return "DEGRADED";
    case fdi::msg::STALE: return "STALE";
  }
  return "UNKNOWN";
}

const char* to_string(fdi::msg::ChannelState s) {
  switch (s) {
    case fdi::msg::CHANNEL_OK: return "OK";
    case fdi::msg::CHANNEL_SUSPECT: return "SUSPECT";
    case fdi::msg::CHANNEL_ISOLATED: return "ISOLATED";
    case fdi::msg::CHANNEL_STALE: return "STALE";
  }
  return "UNKNOWN";
}

const char* to_string(fdi::msg::FaultClass c) {
  switch (c) {
    case fdi::msg::FAULT_NONE: return "none";
    case fdi::msg::FAULT_STEP: return "step";
    case fdi::msg::FAULT_RAMP: return "ramp";
    case fdi::msg::FAULT_STUCK: return "stuck";
    case fdi::msg::FAULT_SPIKE: return "spike";
    case fdi::msg::FAULT_NOISE_INCREASE: return "noise_increase";
  }
  return "?";
}

const char* to_string(fdi::msg::CalibrationState s) {
  switch (s) {
    case fdi::msg::CALIBRATION_NONE: return "none";
    case fdi::msg::CALIBRATING: return "calibrating";
    case fdi::msg::TRACKING: return "tracking";
    case fdi::msg::FROZEN: return "frozen";
  }
  return "?";
}

const char* to_string(fdi::msg::CommandKind k) {
  switch (k) {
    case fdi::msg::CLEAR_ISOLATION: return "CLEAR_ISOLATION";
    case fdi::msg::RECALIBRATE: return "RECALIBRATE";
    case fdi::msg::SWITCH_STRATEGY: return "SWITCH_STRATEGY";
  }
  return "UNKNOWN";
}

const char* to_string(fdi::msg::CommandResult r) {
  switch (r) {
    case fdi::msg::COMMAND_ACCEPTED: return "COMMAND_ACCEPTED";
    case fdi::msg::COMMAND_REFUSED: return "COMMAND_REFUSED";
  }
  return "UNKNOWN";
}

const char* to_string(fdi::msg::Quantity q) {
  return q == fdi::msg::ANGULAR_RATE_DEG_S ? "angular_rate_deg_s" : "specific_force_m_s2";
}

}  // namespace fdi::dds
