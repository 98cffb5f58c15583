#include "fdi/model/sensor_spec.hpp"

#include <cmath>

#include "fdi/model/error.hpp"

namespace fdi {

void validate_sensor_spec(const SensorSpec& s) {
  auto check = [&](double v, const char* what) {
    if (!std::isfinite(v) || v < 0.0)
      throw ModelError("sensor '" + s.name + "': " + what + " must be a finite value >= 0");
  };
  check(s.bias_initial_sigma_deg_s, "initial bias sigma");
  check(s.noise_sigma_deg_s, "noise sigma");
  check(s.bias_rw_sigma_deg_s, "bias random-walk sigma");
  check(s.misalignment_sigma_rad, "misalignment sigma");
  if (!std::isfinite(s.range_deg_s) || s.range_deg_s <= 0.0)
    throw ModelError("sensor '" + s.name + "': range must be > 0");
}

}  // namespace fdi
