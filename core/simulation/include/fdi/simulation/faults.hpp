#pragma once
// Fault modes of sec. 2.2.3, injected into one sensor's raw data from an onset time on,
// plus saturation (not a fault, but it must be handled).
#include <cstdint>
#include <optional>
#include <string>

#include "fdi/simulation/rng.hpp"

namespace fdi {

enum class FaultType {
  step,            // 1: bias jump of magnitude_deg_s
  ramp,            // 2: bias grows as slope_deg_s2 * (t - onset)
  stuck,           // 3: output holds the last healthy value
  cyclic,          // 4: added sinusoid amplitude_deg_s * sin(2 pi frequency_hz (t - onset))
  erratic,         // 5: added broadband non-white noise (first-order Gauss-Markov)
  spike,           // 6: spike_count impulses of magnitude_deg_s, spike_interval_s apart
  stuck_variance,  // 7: held value plus noise whose sigma grows with time
  saturation,      // output limited at limit_deg_s (gain_beyond = slope past the limit)
};

const char* to_string(FaultType type);
std::optional<FaultType> fault_type_from_string(const std::string& name);

struct FaultSpec {
  FaultType type = FaultType::step;
  int channel = 0;           // 0-based channel index
  double onset_s = 0.0;      // first sample with t_k >= onset_s carries the fault (t_k = k dt)
  double duration_s = 0.0;   // 0 = permanent
  double magnitude_deg_s = 0.0;      // step, spike
  double slope_deg_s2 = 0.0;         // ramp
  double amplitude_deg_s = 0.0;      // cyclic
  double frequency_hz = 0.0;         // cyclic
  double sigma_deg_s = 0.0;          // erratic; initial sigma of stuck_variance
  double correlation_time_s = 0.05;  // erratic: Gauss-Markov time constant
  double sigma_growth_deg_s2 = 0.0;  // stuck_variance: d sigma / dt
  int spike_count = 1;               // spike
  double spike_interval_s = 0.0;     // spike: spacing of successive impulses
  double limit_deg_s = 0.0;          // saturation
  double gain_beyond = 0.0;          // saturation: 0 = hard clip
};

/// Throws ModelError on parameters that make no sense for the mode.
void validate_fault_spec(const FaultSpec& spec);

/// First epoch index k (t_k = k dt) that carries a fault starting at onset_s.
long onset_index(double onset_s, double dt_s);

/// Applies one fault to one channel's stream. apply() takes the healthy sample of epoch k
/// and returns the faulty one; it is called once per epoch, in increasing k.
class FaultInjector {
 public:
  FaultInjector(const FaultSpec& spec, double dt_s, std::uint64_t seed);
  const FaultSpec& spec() const { return spec_; }
  long onset_k() const { return onset_k_; }
  bool active(long k) const;
  double apply(long k, double healthy);

 private:
  FaultSpec spec_;
  double dt_s_;
  long onset_k_;
  long end_k_;  // first epoch without the fault (LONG_MAX when permanent)
  Rng rng_;
  double last_healthy_ = 0.0;
  double gauss_markov_ = 0.0;
  bool started_ = false;
  double held_ = 0.0;
};

}  // namespace fdi
