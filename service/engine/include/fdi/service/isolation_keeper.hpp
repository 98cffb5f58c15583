#pragma once
// The service's rules for persisted isolations (docs/service.md, "Persisted isolations"), beside
// the state store that writes the files: restore at start, persist on every change of a
// group's isolated set. No clock: the wall time comes in.
#include <cstdint>
#include <vector>

#include "fdi/service/engine.hpp"
#include "fdi/service/service_config.hpp"
#include "fdi/service/state_store.hpp"

namespace fdi::service {

class IsolationKeeper {
 public:
  IsolationKeeper(StateStore store, const config::ServiceConfig& cfg);
  /// Every group's persisted isolations into the engine (before any DDS entity exists), logged;
  /// a group whose hardware changed since has them released (and its file says so). Returns
  /// whether persistence is on. Throws StateError (a state file that cannot be trusted).
  bool restore(Engine& engine, std::int64_t wall_ns);
  /// Writes the groups whose isolated set changed in this step (before their health goes out);
  /// a failed write is logged (the service goes on), never thrown.
  void persist(const EngineOutput& out, std::int64_t wall_ns);

 private:
  StateStore store_;
  const config::ServiceConfig& cfg_;
  std::vector<PersistedState> persisted_;  // per group, as last written (times of each isolation)
};

}  // namespace fdi::service
