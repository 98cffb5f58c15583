#include "fdi/simulation/retimed_recording.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include "fdi/model/error.hpp"

namespace fdi {

namespace {

// The recording's epoch 0 is put at a Unix-like instant (2023-11-14), so the stamps are as large
// as a ROS 2 header's and the grid's anchoring at t = 0 is exercised.
constexpr std::int64_t kBaseNs = 1'700'000'000'000'000'000;

void check(bool ok, const std::string& what) {
  if (!ok) throw ModelError("retime: " + what);
}

}  // namespace

void validate_retime_spec(const RetimeSpec& s) {
  for (double r : s.rates_hz) check(std::isfinite(r) && r > 0.0, "rates_hz: every rate must be > 0");
  if (s.rates_hz.empty())
    check(std::isfinite(s.rate_min_hz) && std::isfinite(s.rate_max_hz) && s.rate_min_hz > 0.0 && s.rate_max_hz >= s.rate_min_hz,
          "rate range: 0 < min <= max");
  check(std::isfinite(s.drift_ppm) && s.drift_ppm >= 0.0 && s.drift_ppm < 1e5, "drift_ppm: 0 <= drift < 1e5");
  check(std::isfinite(s.jitter_ms) && s.jitter_ms >= 0.0 && s.jitter_ms <= 1000.0, "jitter_ms: 0 .. 1000");
  check(s.burst_min >= 1 && s.burst_max >= s.burst_min && s.burst_max <= 100000, "burst: 1 <= min <= max <= 100000");
  check(std::isfinite(s.delivery_ms) && s.delivery_ms >= 0.0 && s.delivery_ms <= 10000.0, "delivery_ms: 0 .. 10000");
  for (double p : {s.drop_probability, s.late_probability, s.bad_sample_probability})
    check(p >= 0.0 && p <= 1.0, "probabilities must be in [0, 1]");
  check(std::isfinite(s.late_ms) && s.late_ms >= 0.0 && s.late_ms <= 10000.0, "late_ms: 0 .. 10000");
  check(std::isfinite(s.max_gap_ms) && s.max_gap_ms > 0.0 && s.max_gap_ms <= 10000.0, "max_gap_ms: > 0 and <= 10000");
  check(std::isfinite(s.future_tolerance_ms) && s.future_tolerance_ms >= 0.0 && s.future_tolerance_ms <= 1e6,
        "future_tolerance_ms: 0 .. 1e6");
}

std::vector<UnitClock> draw_unit_clocks(const RetimeSpec& spec, int units, std::uint64_t seed) {
  std::vector<UnitClock> clocks(static_cast<std::size_t>(units));
  for (int u = 0; u < units; ++u) {
    Rng rng(derive_seed(seed, 0xC10CULL, static_cast<std::uint64_t>(u)));
    // Always four draws in this order: a change of one setting leaves the other draws alone.
    const double dr = rng.uniform(), dp = rng.uniform(), dd = rng.uniform(), db = rng.uniform();
    UnitClock& c = clocks[static_cast<std::size_t>(u)];
    if (!spec.rates_hz.empty()) {
      const auto n = spec.rates_hz.size();
      c.rate_hz = spec.rates_hz[std::min(n - 1, static_cast<std::size_t>(dr * static_cast<double>(n)))];
    } else {
      c.rate_hz = spec.rate_min_hz * std::pow(spec.rate_max_hz / spec.rate_min_hz, dr);
    }
    c.drift_ppm = (2.0 * dd - 1.0) * spec.drift_ppm;
    c.phase_s = dp / (c.rate_hz * (1.0 + 1e-6 * c.drift_ppm));
    c.burst = spec.burst_min + std::min(spec.burst_max - spec.burst_min, static_cast<int>(db * (spec.burst_max - spec.burst_min + 1)));
  }
  return clocks;
}

std::vector<StampedUnitSample> unit_samples(const Recording& rec, int u, double grid_rate_hz, const UnitClock& clk,
                                            const RetimeSpec& spec, std::uint64_t seed, std::int64_t t0_ns,
                                            UnitRetimeReport* report) {
  validate_retime_spec(spec);
  const double period = static_cast<double>(grid_period_ns(grid_rate_hz));
  const long epochs = rec.epochs;
  std::vector<StampedUnitSample> delivered;
  UnitRetimeReport local;
  UnitRetimeReport& rep = report ? *report : local;
  if (epochs < 2) return delivered;
  const double last_rel_ns = static_cast<double>(epochs - 1) * period;  // the recording's last epoch
  const double jitter_ns = spec.jitter_ms * 1e6;
  const double delivery_ns = spec.delivery_ms * 1e6;
  const auto late_ns = static_cast<std::int64_t>(std::llround(spec.late_ms * 1e6));
  const std::int64_t t0 = t0_ns;
  Rng rng(derive_seed(seed, 0x5A4DULL, static_cast<std::uint64_t>(u)));
  const double p_ns = 1e9 / (clk.rate_hz * (1.0 + 1e-6 * clk.drift_ppm));  // true-time sample spacing
  const double phase_ns = clk.phase_s * 1e9;
  std::deque<StampedUnitSample> pending;  // late deliveries, in arrival order (all late by the same late_ns)
  auto feed = [&](const StampedUnitSample& e) { delivered.push_back(e); };
  for (long n = 0;; ++n) {
    const double rel = phase_ns + static_cast<double>(n) * p_ns;  // true instant, ns after epoch 0
    if (rel > last_rel_ns) break;
    const long burst_last = (n / clk.burst + 1) * clk.burst - 1;
    const std::int64_t arrival =
        t0 + static_cast<std::int64_t>(std::llround(phase_ns + static_cast<double>(burst_last) * p_ns + delivery_ns));
    while (!pending.empty() && pending.front().arrival_ns <= arrival) {
      feed(pending.front());
      pending.pop_front();
    }
    // Four draws per sample, always: drop, jitter, late, bad.
    const double d_drop = rng.uniform(), d_jit = rng.uniform(), d_late = rng.uniform(), d_bad = rng.uniform();
    if (d_drop < spec.drop_probability) {
      ++rep.dropped;
      continue;
    }
    const double x = rel / period;
    const auto i = static_cast<long>(std::floor(x));
    const double f = x - static_cast<double>(i);
    if (!rec.has(i, u) || (f > 0.0 && (i + 1 >= epochs || !rec.has(i + 1, u)))) {
      ++rep.not_recorded;
      continue;
    }
    StampedUnitSample e{};
    const double* a0 = rec.at(i, u);
    const double* a1 = f > 0.0 ? rec.at(i + 1, u) : a0;
    for (int a = 0; a < 3; ++a) e.v[a] = a0[a] + (a1[a] - a0[a]) * f;
    e.stamp_ns = t0 + static_cast<std::int64_t>(std::llround(rel + (2.0 * d_jit - 1.0) * jitter_ns));
    e.arrival_ns = arrival;
    ++rep.samples;
    if (d_late < spec.late_probability) {
      ++rep.late;
      e.arrival_ns += late_ns;
      pending.push_back(e);
      continue;  // (no bad sample after a late one: it would precede its own sample)
    }
    feed(e);
    if (d_bad < spec.bad_sample_probability) {
      // Every kind is a bad sample for any sample the retimer holds: a repeat of this stamp or
      // one before it is not after the last accepted one, whether this sample was taken or not.
      ++rep.bad_injected;
      StampedUnitSample b = e;
      for (double& v : b.v) v = (2.0 * rng.uniform() - 1.0) * 1000.0;
      const int kind = std::min(4, static_cast<int>(rng.uniform() * 5.0));
      const double d = rng.uniform();
      switch (kind) {
        case 0: break;  // repeats
        case 1: b.stamp_ns -= 1 + static_cast<std::int64_t>(d * 50e6); break;  // back, up to 50 ms
        case 2: b.stamp_ns = b.arrival_ns + static_cast<std::int64_t>((1.0 + 99.0 * d) * 1e9); break;  // 1-100 s ahead
        case 3: b.v[static_cast<int>(d * 3.0)] = std::numeric_limits<double>::quiet_NaN(); b.stamp_ns += 1; break;
        default: b.v[static_cast<int>(d * 3.0)] = d < 0.5 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity(); b.stamp_ns += 1; break;
      }
      feed(b);
    }
  }
  while (!pending.empty()) {
    feed(pending.front());
    pending.pop_front();
  }
  return delivered;
}

Recording retime_recording(const Recording& rec, double grid_rate_hz, const RetimeSpec& spec, std::uint64_t seed,
                           RetimeReport* report) {
  validate_retime_spec(spec);
  RetimerConfig rc;
  rc.period_ns = grid_period_ns(grid_rate_hz);
  rc.max_gap_ns = static_cast<std::int64_t>(std::llround(spec.max_gap_ms * 1e6));
  rc.future_tolerance_ns = static_cast<std::int64_t>(std::llround(spec.future_tolerance_ms * 1e6));
  const std::int64_t k0 = kBaseNs / rc.period_ns;  // the grid epoch of the recording's epoch 0
  const std::int64_t t0 = k0 * rc.period_ns;
  const long epochs = rec.epochs;
  const int units = rec.units;

  Recording out;
  out.name = rec.name;
  out.source = rec.source;
  out.sample_rate_hz = rec.sample_rate_hz;
  out.units = units;
  out.epochs = epochs;
  out.unit_names = rec.unit_names;
  out.unit = rec.unit;
  out.report = rec.report;
  out.rate_deg_s.assign(rec.rate_deg_s.size(), 0.0);
  out.present.assign(rec.present.size(), 0);
  if (report) report->units.assign(static_cast<std::size_t>(units), UnitRetimeReport{});
  if (epochs < 2) return out;

  const std::vector<UnitClock> clocks = draw_unit_clocks(spec, units, seed);

  for (int u = 0; u < units; ++u) {
    const UnitClock& clk = clocks[static_cast<std::size_t>(u)];
    UnitRetimeReport rep;
    rep.clock = clk;
    UnitRetimer rt(3, rc);
    long present = 0;
    const std::vector<StampedUnitSample> delivered = unit_samples(rec, u, grid_rate_hz, clk, spec, seed, t0, &rep);
    for (const StampedUnitSample& e : delivered) {
      rt.push(e.stamp_ns, e.v, e.arrival_ns);
      for (int i = 0; i < rt.produced(); ++i) {
        const std::int64_t k = rt.epoch(i) - k0;
        if (k < 0 || k >= epochs) continue;
        const double* v = rt.values(i);
        double* dst = out.at(k, u);
        for (int a = 0; a < 3; ++a) dst[a] = v[a];
        out.present[static_cast<std::size_t>(k) * static_cast<std::size_t>(units) + static_cast<std::size_t>(u)] = 1;
        ++present;
      }
    }
    rep.retimer = rt.counters();
    rep.absent_epochs = epochs - present;
    for (long k = 0; k < epochs; ++k)
      if (out.has(k, u) && rec.has(k, u))
        for (int a = 0; a < 3; ++a) {
          const double d = out.at(k, u)[a] - rec.at(k, u)[a];
          rep.change_sq_sum += d * d;
          ++rep.change_n;
        }
    if (report) report->units[static_cast<std::size_t>(u)] = rep;
  }
  return out;
}

}  // namespace fdi
