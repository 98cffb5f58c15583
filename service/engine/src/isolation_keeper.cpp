// The service's rules for persisted isolations: what is restored at start (and what released
// because the hardware changed), and what is written on every change, with each isolation's
// time. The files themselves: state_store.cpp.
#include "fdi/service/isolation_keeper.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>

namespace fdi::service {

IsolationKeeper::IsolationKeeper(StateStore store, const config::ServiceConfig& cfg) : store_(std::move(store)), cfg_(cfg) {}

bool IsolationKeeper::restore(Engine& engine, std::int64_t wall_ns) {
  persisted_.resize(cfg_.groups.size());
  for (std::size_t gi = 0; gi < cfg_.groups.size(); ++gi) {
    persisted_[gi].group = cfg_.groups[gi].id;
    persisted_[gi].hardware = signature_of(cfg_.groups[gi].group);
  }
  if (!store_.enabled()) {
    spdlog::warn("isolations are not persisted (no state_dir in the config, no --state-dir, no $STATE_DIRECTORY): a restart forgets them");
    return false;
  }
  spdlog::info("isolations persisted in {}", store_.dir());
  for (std::size_t gi = 0; gi < cfg_.groups.size(); ++gi) {
    const auto& g = cfg_.groups[gi];
    const std::string file = store_.path_of(g.id);
    const std::optional<PersistedState> st = store_.load(g.id);  // throws StateError
    if (!st) continue;
    PersistedState& mine = persisted_[gi];
    if (st->hardware.hash() != mine.hardware.hash()) {
      spdlog::warn("group {}: the isolations persisted in {} ({}) are released: the group's hardware changed since ({})", g.id, file,
                   channels_text(st->isolated), describe_difference(st->hardware, mine.hardware));
      mine.written_ns = wall_ns;
      store_.save(mine);  // the file now says so (throws StateError)
      continue;
    }
    const std::vector<int> done = engine.restore_isolations(gi, st->isolated);
    for (std::size_t i = 0; i < st->isolated.size(); ++i) {
      const int c = st->isolated[i];
      if (std::find(done.begin(), done.end(), c) == done.end()) {
        spdlog::warn("group {}: {} names channel_id {}, not a main channel of the group: ignored", g.id, file, c);
        continue;
      }
      mine.isolated.push_back(c);
      mine.isolated_ns.push_back(st->isolated_ns[i]);
      spdlog::info("group {}: restored isolation of sensor {} (channel_id {}) from {}, isolated at {}", g.id, c + 1, c, file,
                   utc_text(st->isolated_ns[i]));
    }
    mine.written_ns = st->written_ns;
  }
  return true;
}

void IsolationKeeper::persist(const EngineOutput& out, std::int64_t wall_ns) {
  for (const IsolationsOut& iso : out.isolations) {
    PersistedState& st = persisted_[iso.group];
    const std::int64_t now = wall_ns;
    std::vector<std::int64_t> times;
    for (int c : iso.isolated) {  // a channel kept keeps its time; a new one is isolated now
      std::int64_t t = now;
      for (std::size_t i = 0; i < st.isolated.size(); ++i)
        if (st.isolated[i] == c) t = st.isolated_ns[i];
      times.push_back(t);
    }
    st.isolated = iso.isolated;
    st.isolated_ns = std::move(times);
    st.written_ns = now;
    if (!store_.enabled()) continue;
    try {
      store_.save(st);
      spdlog::debug("group {}: isolations ({}) written to {}", st.group, channels_text(st.isolated),
                    store_.path_of(st.group));
    } catch (const StateError& e) {
      spdlog::error("group {}: the isolations could not be persisted, a restart would forget them: {}", st.group, e.what());
    }
  }
}

}  // namespace fdi::service
