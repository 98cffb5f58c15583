#pragma once
// Hot standby (docs/service.md, "Hot standby"): several fdi-service instances serve the same
// groups; each runs the whole pipeline on the same samples, and subscribers see one stream.
// Who owns a group's outputs is arbitrated by EXCLUSIVE ownership: on fdi/standby, where every
// instance writes its health with its strength (output_ownership shared, the default: only the
// owner then writes the SHARED fdi/health, fdi/recovered and fdi/calibration, which any reader
// gets), or on fdi/health itself (exclusive: every instance writes the EXCLUSIVE outputs and DDS
// gives readers the strongest live writer's samples; wire.hpp OutputQos). This part of the shell:
//  - reads the arbitration topic (an EXCLUSIVE reader: it gets the owner's samples), so it knows
//    per group whether this instance or another one owns the outputs;
//  - adopts the isolations the owning instance reports that this one lacks (a standby started
//    late, or a primary coming back, carries the same latched verdicts), when the owner is
//    authenticated (DDS Security) or the config trusts the unsecured domain
//    (adopt_unsecured_isolations: anyone there can write fdi/health);
//  - holds this instance's outputs for takeover_warmup_ms after its start and after a stall of
//    its worker (SIGSTOP/SIGCONT, starvation), when ownership_strength > 0, so that a primary
//    coming back takes over with a warm pipeline and the adopted isolations, without a flap;
//  - republishes every group's health at once when another instance's writer loses its
//    liveliness (the takeover is seen within the lease, not at the next heartbeat), when this
//    instance becomes a group's owner, and when a reader of fdi/health joins (a VOLATILE one,
//    as with default QoS, gets no stored sample).
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "fdi/dds/domain.hpp"
#include "fdi/dds/stall_clock.hpp"
#include "fdi/service/engine.hpp"
#include "fdi.h"

namespace fdi::service {

class StandbyWatch {
 public:
  /// `own_arbitration_writer` is this instance's writer of the arbitration topic (fdi/standby, or
  /// fdi/health with exclusive outputs: HealthPublisher::arbitration_writer); its samples are
  /// told apart from the other instances' by their publication handle.
  StandbyWatch(dds::Domain& domain, const config::ServiceConfig& cfg,
               const eprosima::fastdds::dds::DataWriter* own_arbitration_writer, std::int64_t start_ns);

  /// Once per worker pass, before the engine's step: reads the owners' health, adopts their
  /// isolations (into `out`: persisted and logged like any), notices stalls and lost owners.
  /// `health_reader_joined`: a reader of fdi/health matched since the last pass
  /// (HealthPublisher::health_reader_joined).
  void poll(std::int64_t now_ns, Engine& engine, EngineOutput& out, bool health_reader_joined = false);
  /// Whether this instance's outputs are held now (nothing is written). Checks for a stall
  /// since poll() first: a worker stopped between them must not write what it had.
  bool holding(std::int64_t now_ns, std::vector<LogLine>& logs) {
    now_ns_ = now_ns;
    check_stall(now_ns, logs);
    return held_;
  }
  /// Whether this instance owns group `gi` as last seen by its own arbitration reader, and
  /// writes its outputs: from kHandoverMs after it took the group from another live instance
  /// (that one stops when it reads this one's arbitration sample: no two streams at once).
  /// (Before the first sample is read back, and while holding: whether it will own it.)
  bool owner(std::size_t gi) const {
    if (gi >= groups_.size()) return false;
    const GroupView& g = groups_[gi];
    return g.known ? g.owner && !held_ && now_ns_ >= g.writes_from_ns : !held_;
  }
  /// How long a new owner waits before it writes a group that another instance owned.
  static constexpr long kHandoverMs = 50;

 private:
  struct GroupView {
    bool owner = false;
    bool known = false;        // a health sample of the group has been read
    std::string owner_name;    // the participant that owns it ("" = this instance)
    bool owner_stale = false;  // the owner's last health said STALE
    std::int64_t writes_from_ns = 0;  // owner: writes the outputs from then on (handover)
  };
  /// A hold may end: its time is up and every group another instance serves is live here too
  /// (not STALE unless the owner says STALE as well), or 5 x the warm-up has passed.
  bool warm(std::int64_t now_ns, const Engine& engine) const;
  /// Starts (or extends) a hold after a stall of the worker longer than kStallMs.
  void check_stall(std::int64_t now_ns, std::vector<LogLine>& logs);
  /// Notes who owns group gi; true when this instance has just become its owner.
  bool note_owner(std::size_t gi, bool own, const std::string& name, std::vector<LogLine>& logs);
  /// Health of every group now, and every `step_ms` for `count` steps after (merged with any
  /// pending ones).
  void republish_soon(std::int64_t now_ns, Engine& engine, long step_ms, int count);

  dds::Domain& domain_;
  const config::ServiceConfig& cfg_;
  eprosima::fastdds::dds::InstanceHandle_t own_handle_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::string reader_error_;  // why there is no reader (logged once)
  bool adopt_ = false;        // isolations adopted from the owner (secured, or trusted by config)
  std::vector<GroupView> groups_;
  std::int64_t hold_until_ns_ = 0;
  std::int64_t hold_started_ns_ = 0;
  bool held_ = false;                    // a hold is on (its end is logged once)
  dds::TickGap worker_gap_;  // between two checks: a stalled worker
  std::vector<std::int64_t> republish_at_ns_;  // pending extra republishes after a takeover
  std::int32_t not_alive_seen_ = 0;
  std::int64_t now_ns_ = 0;  // of the last poll() or holding()
  fdi::msg::Health sample_;  // reused
};

}  // namespace fdi::service
