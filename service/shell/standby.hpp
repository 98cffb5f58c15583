#pragma once
// Hot standby (docs/service.md, "Hot standby"): several fdi-service instances serve the same
// groups; each runs the whole pipeline on the same samples, and subscribers see one stream
// because fdi/health, fdi/recovered and fdi/calibration are written with EXCLUSIVE ownership
// (the strongest live writer of a group owns it; wire.hpp OutputQos). This part of the shell:
//  - reads fdi/health like any subscriber (an EXCLUSIVE reader: it gets the owner's samples),
//    so it knows per group whether this instance or another one owns the outputs;
//  - adopts the isolations the owning instance reports that this one lacks (a standby started
//    late, or a primary coming back, carries the same latched verdicts), when the owner is
//    authenticated (DDS Security) or the config trusts the unsecured domain
//    (adopt_unsecured_isolations: anyone there can write fdi/health);
//  - holds this instance's outputs for takeover_warmup_ms after its start and after a stall of
//    its worker (SIGSTOP/SIGCONT, starvation), when ownership_strength > 0, so that a primary
//    coming back takes over with a warm pipeline and the adopted isolations, without a flap;
//  - republishes every group's health at once when another instance's writer loses its
//    liveliness (the takeover is seen within the lease, not at the next heartbeat).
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
  /// `own_health_writer` is this instance's fdi/health writer (its samples are told apart from
  /// the other instances' by their publication handle).
  StandbyWatch(dds::Domain& domain, const config::ServiceConfig& cfg,
               const eprosima::fastdds::dds::DataWriter* own_health_writer, std::int64_t start_ns);

  /// Once per worker pass, before the engine's step: reads the owners' health, adopts their
  /// isolations (into `out`: persisted and logged like any), notices stalls and lost owners.
  void poll(std::int64_t now_ns, Engine& engine, EngineOutput& out);
  /// Whether this instance's outputs are held now (nothing is written). Checks for a stall
  /// since poll() first: a worker stopped between them must not write what it had.
  bool holding(std::int64_t now_ns, std::vector<LogLine>& logs) {
    check_stall(now_ns, logs);
    return held_;
  }
  /// Whether this instance owned group `gi`'s health as last seen by its own reader.
  /// (Before the first sample is read back, and while holding: whether it will own it.)
  bool owner(std::size_t gi) const {
    if (gi >= groups_.size()) return false;
    return groups_[gi].known ? groups_[gi].owner && !held_ : !held_;
  }

 private:
  struct GroupView {
    bool owner = false;
    bool known = false;        // a health sample of the group has been read
    std::string owner_name;    // the participant that owns it ("" = this instance)
    bool owner_stale = false;  // the owner's last health said STALE
  };
  /// A hold may end: its time is up and every group another instance serves is live here too
  /// (not STALE unless the owner says STALE as well), or 5 x the warm-up has passed.
  bool warm(std::int64_t now_ns, const Engine& engine) const;
  /// Starts (or extends) a hold after a stall of the worker longer than kStallMs.
  void check_stall(std::int64_t now_ns, std::vector<LogLine>& logs);
  void note_owner(std::size_t gi, bool own, const std::string& name, std::vector<LogLine>& logs);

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
  fdi::msg::Health sample_;  // reused
};

}  // namespace fdi::service
