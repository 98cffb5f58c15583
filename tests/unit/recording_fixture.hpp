#pragma once
// A Recording in memory for the unit tests: its shape (units named imu1.., every sample present,
// values 0, one load report per unit), filled in by the test.
#include <cmath>
#include <cstddef>
#include <string>

#include "fdi/simulation/recording.hpp"

namespace fdi::test {

inline Recording blank_recording(const std::string& name, int units, double duration_s, double rate_hz) {
  Recording r;
  r.name = name;
  r.source = "memory";
  r.sample_rate_hz = rate_hz;
  r.units = units;
  r.epochs = std::lround(duration_s * rate_hz);
  for (int u = 0; u < units; ++u) r.unit_names.push_back("imu" + std::to_string(u + 1));
  r.rate_deg_s.assign(static_cast<std::size_t>(r.epochs * units * 3), 0.0);
  r.present.assign(static_cast<std::size_t>(r.epochs * units), 1);
  r.report.resize(static_cast<std::size_t>(units));
  return r;
}

}  // namespace fdi::test
