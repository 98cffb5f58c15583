#pragma once
// A strategy's estimate of a fault: what the health report says about it.
#include <cstdint>

namespace fdi {

/// What kind of fault the evidence since the onset looks like (the estimate reported in
/// health; the simulator's injected modes are fdi::FaultType).
enum class FaultClass : std::uint8_t { none, step, ramp, stuck, spike, noise_increase };
const char* to_string(FaultClass c);

/// A strategy's estimate of one channel's fault: the one C++ form of it (the plugin ABI's
/// fdi_fault_estimate and the IDL's FaultEstimate are converted from it in one place each:
/// the plugin host and the DDS shell).
struct FaultEstimate {
  int channel = -1;               // the channel it is about (mains, then the helper); -1 none
  FaultClass kind = FaultClass::none;
  long onset_k = -1;              // epoch of the estimated onset
  double magnitude = 0.0;         // step: size; ramp: size now; noise: added sigma (channel unit)
  double slope_per_s = 0.0;       // ramp: growth (channel unit per second)
};

}  // namespace fdi
