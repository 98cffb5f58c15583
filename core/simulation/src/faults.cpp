#include "fdi/simulation/faults.hpp"

#include <climits>
#include <cmath>

#include "fdi/model/error.hpp"
#include "fdi/model/units.hpp"

namespace fdi {

namespace {
struct Name {
  FaultType type;
  const char* name;
};
constexpr Name kNames[] = {{FaultType::step, "step"},       {FaultType::ramp, "ramp"},
                           {FaultType::stuck, "stuck"},     {FaultType::cyclic, "cyclic"},
                           {FaultType::erratic, "erratic"}, {FaultType::spike, "spike"},
                           {FaultType::stuck_variance, "stuck_variance"},
                           {FaultType::saturation, "saturation"}};
}  // namespace

const char* to_string(FaultType type) {
  for (const auto& n : kNames)
    if (n.type == type) return n.name;
  return "unknown";
}

std::optional<FaultType> fault_type_from_string(const std::string& name) {
  for (const auto& n : kNames)
    if (name == n.name) return n.type;
  return std::nullopt;
}

long onset_index(double onset_s, double dt_s) {
  // Tolerate the rounding of k * dt: 20 s at 100 Hz is epoch 2000.
  return static_cast<long>(std::ceil(onset_s / dt_s - 1e-9));
}

void validate_fault_spec(const FaultSpec& f) {
  auto bad = [&](const std::string& what) {
    throw ModelError(std::string("fault '") + to_string(f.type) + "': " + what);
  };
  if (!std::isfinite(f.onset_s) || f.onset_s < 0.0) bad("onset must be >= 0 s");
  if (!std::isfinite(f.duration_s) || f.duration_s < 0.0) bad("duration must be >= 0 s (0 = permanent)");
  switch (f.type) {
    case FaultType::cyclic:
      if (!(f.frequency_hz > 0.0)) bad("frequency must be > 0 Hz");
      break;
    case FaultType::erratic:
      if (!(f.sigma_deg_s >= 0.0)) bad("sigma must be >= 0");
      if (!(f.correlation_time_s > 0.0)) bad("correlation time must be > 0 s");
      break;
    case FaultType::spike:
      if (f.spike_count < 1) bad("spike count must be >= 1");
      if (f.spike_count > 1 && !(f.spike_interval_s > 0.0)) bad("spike interval must be > 0 s for several spikes");
      break;
    case FaultType::stuck_variance:
      if (!(f.sigma_deg_s >= 0.0) || !(f.sigma_growth_deg_s2 >= 0.0)) bad("sigma and its growth must be >= 0");
      break;
    case FaultType::saturation:
      if (!(f.limit_deg_s > 0.0)) bad("limit must be > 0");
      if (!(f.gain_beyond >= 0.0)) bad("gain beyond the limit must be >= 0");
      break;
    default:
      break;
  }
}

FaultInjector::FaultInjector(const FaultSpec& spec, double dt_s, std::uint64_t seed)
    : spec_(spec), dt_s_(dt_s), onset_k_(onset_index(spec.onset_s, dt_s)), rng_(seed) {
  end_k_ = spec.duration_s > 0.0 ? onset_index(spec.onset_s + spec.duration_s, dt_s) : LONG_MAX;
  validate_fault_spec(spec_);
}

bool FaultInjector::active(long k) const { return k >= onset_k_ && k < end_k_; }

double FaultInjector::apply(long k, double healthy) {
  if (!active(k)) {
    last_healthy_ = healthy;
    return healthy;
  }
  const double tau_s = static_cast<double>(k - onset_k_) * dt_s_;  // time since onset
  if (!started_) {
    started_ = true;
    held_ = last_healthy_;
  }
  switch (spec_.type) {
    case FaultType::step:
      return healthy + spec_.magnitude_deg_s;
    case FaultType::ramp:
      return healthy + spec_.slope_deg_s2 * tau_s;
    case FaultType::stuck:
      return held_;
    case FaultType::cyclic:
      return healthy + spec_.amplitude_deg_s * std::sin(2.0 * units::kPi * spec_.frequency_hz * tau_s);
    case FaultType::erratic: {
      // First-order Gauss-Markov: stationary std sigma, correlation time T (coloured noise).
      const double a = std::exp(-dt_s_ / spec_.correlation_time_s);
      gauss_markov_ = a * gauss_markov_ + spec_.sigma_deg_s * std::sqrt(1.0 - a * a) * rng_.normal();
      return healthy + gauss_markov_;
    }
    case FaultType::spike: {
      const long since = k - onset_k_;
      const long every = spec_.spike_count > 1 ? std::max(1L, std::lround(spec_.spike_interval_s / dt_s_)) : 1;
      if (since % every == 0 && since / every < spec_.spike_count) return healthy + spec_.magnitude_deg_s;
      return healthy;
    }
    case FaultType::stuck_variance: {
      const double sigma = spec_.sigma_deg_s + spec_.sigma_growth_deg_s2 * tau_s;
      return held_ + sigma * rng_.normal();
    }
    case FaultType::saturation: {
      const double mag = std::abs(healthy);
      if (mag <= spec_.limit_deg_s) return healthy;
      const double out = spec_.limit_deg_s + spec_.gain_beyond * (mag - spec_.limit_deg_s);
      return std::copysign(out, healthy);
    }
  }
  return healthy;
}

}  // namespace fdi
