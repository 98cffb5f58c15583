// Fuzz target `group_monitor`: the service's per-group core (EpochAligner inside GroupMonitor,
// the pipeline and a real strategy plugin) fed a sequence of operations decoded from the fuzz
// bytes: samples (any channel, epoch, value incl. NaN/Inf/huge/raw bits, writer timestamp,
// source), whole consistent epochs with an optional bias on one channel (so that detection and
// isolation are reached), transport loss events, process() at a receiver clock that only goes
// forward, restored isolations, cleared isolations and a recalibration. After every step the
// invariants the API states are checked (see check()). Groups: aux_sensor (4 mains + 1 helper,
// aux_sensor plugin), parity_glr (owns detection) and quadrotor_mimu (4 x 3-axis units,
// imu_array plugin).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "fdi/config/group_config.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/runtime/group_monitor.hpp"
#include "fuzz_common.hpp"

namespace {

using fdi::fuzz::Bytes;

struct Fixture {
  fdi::GroupModel group;
  fdi::StrategyFactory factory;
};

const std::vector<Fixture>& fixtures() {
  static const std::vector<Fixture> all = [] {
    std::vector<Fixture> f;
    for (const char* name : {"aux_sensor", "parity_glr", "quadrotor_mimu"}) {
      fdi::GroupModel g = fdi::config::load_group(fdi::fuzz::source_path(std::string("configs/groups/") + name + ".yaml"));
      fdi::StrategyFactory make = fdi::make_strategy_factory(g);
      f.push_back({std::move(g), std::move(make)});
    }
    return f;
  }();
  return all;
}

double pick_value(Bytes& in, double nominal) {
  switch (in.byte() % 8) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return (in.byte() & 1) ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    case 2: return (in.byte() & 1 ? 1.0 : -1.0) * std::numeric_limits<double>::max();
    case 3: return in.take<double>();  // any bit pattern
    case 4: return std::numeric_limits<double>::denorm_min();
    default: return nominal + static_cast<double>(in.take<std::int16_t>()) * 1e-4;
  }
}

void check(fdi::GroupMonitor& m, const fdi::GroupModel& g, std::int64_t now_ns) {
  const int n = m.channels();
  const int n_main = static_cast<int>(g.h.rows());
  const fdi::GroupHealth& h = m.health(now_ns);
  FDI_FUZZ_CHECK(static_cast<int>(h.channels.size()) == n, "one ChannelHealth per channel");
  FDI_FUZZ_CHECK(h.isolated_channel >= -1 && h.isolated_channel <= n_main, "isolated_channel in range");
  for (int c : h.isolated_channels) FDI_FUZZ_CHECK(c >= 0 && c <= n_main, "isolated channels in range");
  for (int c : m.isolated_mains()) FDI_FUZZ_CHECK(c >= 0 && c < n_main, "isolated mains are mains");
  FDI_FUZZ_CHECK(std::isfinite(h.statistic) || h.state == fdi::GroupState::stale || !h.can_detect,
                 "a detecting group's statistic is finite");
  FDI_FUZZ_CHECK(h.fault.channel >= -1 && h.fault.channel <= n, "fault estimate's channel in range");
  const auto tot = h.rejected.nan + h.rejected.inf + h.rejected.out_of_range + h.rejected.duplicate +
                   h.rejected.out_of_order + h.rejected.unknown_channel + h.rejected.conflicting;
  FDI_FUZZ_CHECK(tot == h.rejected.total(), "reject counters add up");
  m.changed_since_published(now_ns);
}

void check_estimates(const std::vector<fdi::RecoveredEstimate>& out, const fdi::GroupModel& g) {
  const int n_main = static_cast<int>(g.h.rows());
  for (const fdi::RecoveredEstimate& e : out) {
    FDI_FUZZ_CHECK(n_main >= 64 || (e.used_mask >> n_main) == 0, "used_mask names mains only");
    FDI_FUZZ_CHECK(e.epoch <= e.input_epoch, "the filtered epoch is not after the newest input");
    if (e.used_mask != 0 && e.state != fdi::GroupState::stale) {
      FDI_FUZZ_CHECK(e.estimate.allFinite(), "a valid estimate is finite");
      FDI_FUZZ_CHECK(std::isfinite(e.gdop) && e.gdop >= 0.0, "a valid estimate's gdop is finite");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const Fixture& fx = fixtures()[in.byte() % fixtures().size()];
  const fdi::GroupModel& g = fx.group;
  fdi::AlignerConfig ac;
  ac.buffer_epochs = 1 + in.byte() % 32;
  ac.timeout_ns = 1'000'000 * (1 + in.byte() % 100);
  ac.stale_ns = 1'000'000 * (1 + in.byte());
  ac.max_ahead_epochs = 1 + in.take<std::uint16_t>();
  fdi::GroupMonitor m("fuzz", g, fx.factory(), ac);

  const int n = m.channels();
  const int n_main = static_cast<int>(g.h.rows());
  // Every channel sees the same body rate, which moves (a constant one would be a frozen unit
  // to imu_array): epoch k's noiseless value of channel c.
  const auto nominal = [&](int c, std::uint64_t k) {
    const double t = static_cast<double>(k % 100000) * g.dt_s();
    const Eigen::Vector3d w(0.5 + 0.2 * std::sin(2.0 * t), -0.25 + 0.1 * std::cos(3.0 * t), 1.0 + 0.3 * std::sin(0.7 * t));
    if (c < 0 || c >= n) return 0.0;
    return c < n_main ? g.h.row(c).dot(w) : g.helper_axis.dot(w);
  };

  std::int64_t now_ns = 1'000'000'000;
  std::uint64_t epoch = 0;
  std::vector<fdi::RecoveredEstimate> out;
  int steps = 0;
  while (!in.empty() && steps++ < 4000) {
    const std::uint8_t op = in.byte();
    switch (op % 10) {
      case 0: case 1: {  // one sample
        const int c = static_cast<int>(in.byte() % (n + 3)) - 1;  // -1 .. n+1: unknown ones too
        const std::uint8_t how = in.byte();
        std::uint64_t k = epoch + static_cast<std::uint64_t>(static_cast<std::int64_t>(static_cast<std::int8_t>(how)));
        if ((how & 0x81) == 0x81) k = in.take<std::uint64_t>();  // anywhere
        const double v = pick_value(in, nominal(c, k));
        const std::int64_t ts = (in.byte() & 1) ? in.take<std::int64_t>() : now_ns;
        m.on_sample(c, k, v, ts, now_ns, in.byte() % 3);
        break;
      }
      case 2: case 3: case 4: {  // whole epochs, consistent, a bias on one channel maybe
        const int count = 1 + in.byte() % 64;
        const int faulty = static_cast<int>(in.byte() % (n + 1));  // n: none
        const double bias = static_cast<double>(in.take<std::int8_t>()) * 1e-3 * static_cast<double>(1 << (in.byte() % 8));
        const int skip = static_cast<int>(in.byte() % (n + 4));  // a channel left out (>= n: none)
        for (int e = 0; e < count; ++e, ++epoch) {
          now_ns += static_cast<std::int64_t>(std::llround(g.dt_s() * 1e9));
          for (int c = 0; c < n; ++c) {
            if (c == skip) continue;
            const double v = nominal(c, epoch) + (c == faulty ? bias : 0.0);
            m.on_sample(c, epoch, v, now_ns, now_ns, 1);
          }
          m.process(now_ns, out);
        }
        break;
      }
      case 5: now_ns += static_cast<std::int64_t>(in.take<std::uint16_t>()) * 100'000; break;  // up to 6.5 s
      case 6: {  // the transport lost a channel
        const int c = static_cast<int>(in.byte() % n);
        const std::uint32_t why = (in.byte() & 1) ? fdi::reason::lost_timeout : fdi::reason::writer_gone;
        m.on_channel_lost(c, why, now_ns);
        break;
      }
      case 7: {  // restored isolations (a persisted verdict), any channel numbers
        std::vector<int> cs;
        const int k = in.byte() % 4;
        for (int i = 0; i < k; ++i) cs.push_back(static_cast<int>(in.take<std::int8_t>()));
        for (int c : m.restore_isolations(cs)) FDI_FUZZ_CHECK(c >= 0 && c < n_main, "restored isolations are mains");
        break;
      }
      case 8: {  // an operator clears one isolation or all
        const int c = static_cast<int>(in.take<std::int8_t>());
        const int cleared = m.clear_isolation(c < -1 ? -1 : c);
        FDI_FUZZ_CHECK(cleared >= 0 && cleared <= n, "cleared count in range");
        break;
      }
      default: {  // switch to a fresh strategy of the same plugin (what RECALIBRATE/SWITCH do)
        if (in.byte() % 8 == 0) m.replace_strategy(fx.factory());
        break;
      }
    }
    check_estimates(out, g);
    out.clear();
    m.process(now_ns, out);
    check_estimates(out, g);
    out.clear();
    check(m, g, now_ns);
  }
  if (std::getenv("FDI_FUZZ_VERBOSE")) {
    const fdi::GroupHealth& h = m.health(now_ns);
    std::fprintf(stderr, "  %s: %d steps, state %s, isolated %zu (last %d), rejected %llu\n", g.name.c_str(), steps,
                 fdi::to_string(h.state), h.isolated_channels.size(), h.isolated_channel,
                 static_cast<unsigned long long>(h.rejected.total()));
  }
  return 0;
}
