#pragma once
// One sensor's specification (the parameters of eq. 2.33-2.35), as a sensor file gives it.
#include <string>

namespace fdi {

struct SensorSpec {
  std::string name;
  // Values are in the group's unit: deg/s for gyros (the names below), m/s^2 for
  // accelerometers (a sensor file written with *_m_s2 keys sets unit = "m_s2").
  std::string unit = "deg_s";
  double bias_initial_sigma_deg_s = 0.0;  // sigma_B0, turn-on bias
  double noise_sigma_deg_s = 0.0;         // sigma_nu, white noise per sample
  double bias_rw_sigma_deg_s = 0.0;       // sigma_eta of eq. 2.34 (increment = eta * dt)
  double range_deg_s = 0.0;               // saturation: |m| <= range
  double misalignment_sigma_rad = 0.0;    // std of each element of S (0 = perfectly aligned)
  double price_usd = 0.0;                 // informational (cost comparisons)
};

/// Throws ModelError if a spec has a negative sigma or a non-positive range.
void validate_sensor_spec(const SensorSpec& spec);

}  // namespace fdi
