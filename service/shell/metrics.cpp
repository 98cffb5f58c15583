#include "metrics.hpp"

#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <array>
#include <stdexcept>

#include "ingest.hpp"
#include "fdi/dds/wire.hpp"

namespace fdi::service {

namespace {
constexpr std::array<GroupState, 5> kStates{GroupState::nominal, GroupState::fault_detected, GroupState::isolated,
                                            GroupState::degraded, GroupState::stale};
/// Every verdict a sample can get: accepted, then the reject categories (one `verdict` label each).
#define FDI_VERDICT(name) SampleVerdict::name,
constexpr std::array kVerdicts{SampleVerdict::accepted, FDI_SAMPLE_REJECT_CATEGORIES(FDI_VERDICT)};
#undef FDI_VERDICT

/// A prometheus counter that follows a running total kept elsewhere (a total that went down,
/// e.g. a restarted count, is taken as new counts from zero).
struct TotalCounter {
  prometheus::Counter* counter = nullptr;
  std::uint64_t seen = 0;
  void follow(std::uint64_t total) {
    const std::uint64_t delta = total >= seen ? total - seen : total;
    if (delta > 0) counter->Increment(static_cast<double>(delta));
    seen = total;
  }
};

// Recovered latency: sample timestamp -> recovered publish [s], 100 us .. 1 s.
const prometheus::Histogram::BucketBoundaries kLatencyBuckets_s{1e-4, 2.5e-4, 5e-4, 1e-3, 2.5e-3, 5e-3, 1e-2,
                                                                2.5e-2, 5e-2, 0.1, 0.25, 0.5, 1.0};
}  // namespace

struct Metrics::Impl {
  struct Group {
    std::array<TotalCounter, kVerdicts.size()> samples;
    std::uint64_t fed = 0;  // sample events handed to the engine (accepted = fed - rejected)
    TotalCounter epochs, incomplete, strategy_errors;
    bool was_disabled = false;
    std::uint64_t errors = 0;
    std::array<prometheus::Gauge*, kStates.size()> state{};
    prometheus::Gauge* disabled = nullptr;
    prometheus::Gauge* last_epoch = nullptr;
    prometheus::Gauge* isolated = nullptr;
    prometheus::Gauge* owner = nullptr;
    prometheus::Histogram* latency = nullptr;
  };

  std::shared_ptr<prometheus::Registry> registry = std::make_shared<prometheus::Registry>();
  std::unique_ptr<prometheus::Exposer> exposer;
  std::vector<Group> groups;
  TotalCounter overruns, unknown_group, undecodable;
  prometheus::Gauge* queue_depth = nullptr;
  prometheus::Gauge* strength = nullptr;
};

Metrics::Metrics(const std::string& listen, const config::ServiceConfig& cfg) : impl_(std::make_unique<Impl>()) {
  using prometheus::BuildCounter;
  using prometheus::BuildGauge;
  using prometheus::BuildHistogram;
  Impl& m = *impl_;
  prometheus::Registry& r = *m.registry;
  const prometheus::Labels service{{"service", cfg.name}};
  auto& samples = BuildCounter().Name("fdi_samples_total").Help("Samples handed to a group, by the verdict of its input checks (accepted or the reject reason)").Labels(service).Register(r);
  auto& epochs = BuildCounter().Name("fdi_epochs_total").Help("Epochs whose recovered estimate was published (none while a hot standby holds its outputs)").Labels(service).Register(r);
  auto& incomplete = BuildCounter().Name("fdi_incomplete_epochs_total").Help("Epochs closed without every channel (alignment timeout)").Labels(service).Register(r);
  auto& last_epoch = BuildGauge().Name("fdi_group_last_epoch").Help("Newest epoch the group processed (moves on a holding standby too)").Labels(service).Register(r);
  auto& state = BuildGauge().Name("fdi_group_state").Help("1 for the group's current health state, 0 for the others").Labels(service).Register(r);
  auto& disabled = BuildGauge().Name("fdi_strategy_disabled").Help("1 while the group's isolation strategy is disabled (after an error)").Labels(service).Register(r);
  auto& errors = BuildCounter().Name("fdi_strategy_errors_total").Help("Times the group's isolation strategy failed and was disabled").Labels(service).Register(r);
  auto& isolated = BuildGauge().Name("fdi_isolated_channels").Help("Channels isolated in the group now").Labels(service).Register(r);
  auto& owner = BuildGauge().Name("fdi_ownership_owner").Help("1 while this instance owns the group's health and recovered streams").Labels(service).Register(r);
  auto& latency = BuildHistogram().Name("fdi_recovered_latency_seconds").Help("Newest sample's timestamp to the recovered estimate's publication (Recovered.latency_ns)").Labels(service).Register(r);
  for (const auto& g : cfg.groups) {
    Impl::Group grp;
    for (std::size_t v = 0; v < kVerdicts.size(); ++v)
      grp.samples[v].counter = &samples.Add({{"group", g.id}, {"verdict", to_string(kVerdicts[v])}});
    grp.epochs.counter = &epochs.Add({{"group", g.id}});
    grp.incomplete.counter = &incomplete.Add({{"group", g.id}});
    for (std::size_t s = 0; s < kStates.size(); ++s) grp.state[s] = &state.Add({{"group", g.id}, {"state", to_string(kStates[s])}});
    grp.disabled = &disabled.Add({{"group", g.id}});
    grp.last_epoch = &last_epoch.Add({{"group", g.id}});
    grp.strategy_errors.counter = &errors.Add({{"group", g.id}});
    grp.isolated = &isolated.Add({{"group", g.id}});
    grp.owner = &owner.Add({{"group", g.id}});
    grp.owner->Set(1.0);
    grp.latency = &latency.Add({{"group", g.id}}, kLatencyBuckets_s);
    m.groups.push_back(grp);
  }
  m.overruns.counter = &BuildCounter().Name("fdi_ingest_queue_overruns_total").Help("Samples dropped because the ingest queue was full").Labels(service).Register(r).Add({});
  m.unknown_group.counter = &BuildCounter().Name("fdi_samples_unknown_group_total").Help("Samples for a group id this service does not run").Labels(service).Register(r).Add({});
  m.undecodable.counter = &BuildCounter().Name("fdi_samples_undecodable_total").Help("Samples whose payload did not decode (dropped)").Labels(service).Register(r).Add({});
  m.queue_depth = &BuildGauge().Name("fdi_ingest_queue_depth").Help("Events waiting in the ingest queue when the worker last took them").Labels(service).Register(r).Add({});
  BuildGauge().Name("fdi_ingest_queue_capacity").Help("Events the ingest queue holds before it drops the oldest").Labels(service).Register(r).Add({}).Set(static_cast<double>(Ingest::kMaxQueue));
  m.strength = &BuildGauge().Name("fdi_ownership_strength").Help("This instance's DDS ownership strength on fdi/health and fdi/recovered").Labels(service).Register(r).Add({});
  m.strength->Set(static_cast<double>(cfg.ownership_strength));
  try {
    m.exposer = std::make_unique<prometheus::Exposer>(listen, 1);
  } catch (const std::exception& e) {
    throw std::runtime_error("metrics: cannot listen on " + listen + ": " + e.what());
  }
  m.exposer->RegisterCollectable(m.registry);
}

Metrics::~Metrics() = default;

int Metrics::port() const {
  const std::vector<int> ports = impl_->exposer->GetListeningPorts();
  return ports.empty() ? -1 : ports.front();
}

void Metrics::update(const std::vector<Event>& batch, const EngineOutput& out, const IngestCounters& counters, const Engine& engine) {
  Impl& m = *impl_;
  for (const Event& e : batch)
    if (e.kind == Event::Kind::sample && e.group >= 0 && static_cast<std::size_t>(e.group) < m.groups.size())
      ++m.groups[static_cast<std::size_t>(e.group)].fed;
  m.queue_depth->Set(static_cast<double>(batch.size()));
  m.overruns.follow(counters.overrun);
  m.unknown_group.follow(counters.unknown_group);
  m.undecodable.follow(counters.undecodable);

  const std::int64_t now = dds::wall_ns();  // as fill_recovered's: the publication just happened
  std::vector<std::uint64_t> epochs(m.groups.size(), 0);
  for (const RecoveredOut& r : out.recovered) {
    if (r.group >= m.groups.size()) continue;
    ++epochs[r.group];
    m.groups[r.group].latency->Observe(static_cast<double>(now - r.estimate.source_timestamp_ns) * 1e-9);
  }
  for (std::size_t gi = 0; gi < m.groups.size() && gi < engine.groups(); ++gi) {
    Impl::Group& g = m.groups[gi];
    const GroupHealth& h = engine.monitor(gi).last_health();
    const std::uint64_t rejected = h.rejected.total();
    for (std::size_t v = 0; v < kVerdicts.size(); ++v)
      g.samples[v].follow(kVerdicts[v] == SampleVerdict::accepted ? (g.fed > rejected ? g.fed - rejected : 0)
                                                                 : h.rejected.of(kVerdicts[v]));
    g.epochs.follow(g.epochs.seen + epochs[gi]);
    g.incomplete.follow(h.rejected.incomplete_epochs);
    for (std::size_t s = 0; s < kStates.size(); ++s) g.state[s]->Set(h.state == kStates[s] ? 1.0 : 0.0);
    if (h.strategy_disabled && !g.was_disabled) ++g.errors;
    g.was_disabled = h.strategy_disabled;
    g.strategy_errors.follow(g.errors);
    g.disabled->Set(h.strategy_disabled ? 1.0 : 0.0);
    g.isolated->Set(static_cast<double>(h.isolated_channels.size()));
    g.last_epoch->Set(static_cast<double>(h.last_epoch));
  }
}

void Metrics::set_owner(std::size_t group, bool owner) {
  if (group < impl_->groups.size()) impl_->groups[group].owner->Set(owner ? 1.0 : 0.0);
}

void Metrics::set_ownership_strength(long strength) { impl_->strength->Set(static_cast<double>(strength)); }

}  // namespace fdi::service
