#pragma once
// A multi-unit log in memory, on one epoch grid: what a replay (fdi-sim) and the real-data
// Monte Carlo read, whatever file layout it came from (the loaders are in simulator/recording).
#include <cstdint>
#include <string>
#include <vector>

namespace fdi {

/// What a loader found and did while matching the units' rows to one epoch grid.
struct UnitLoadReport {
  std::string file;          // where this unit's rows came from
  long rows = 0;             // data rows read
  long zero_rows = 0;        // start-up rows of all-zero values, skipped
  long dropped = 0;          // epochs of the grid with no row from this unit (present = 0)
  long repeated = 0;         // rows repeating an epoch already taken (the first one kept)
  long out_of_grid = 0;      // rows whose time falls between epochs (rejected)
  // Bad samples, as on the wire (the replay goes on without them: their epochs are absent):
  long non_finite = 0;       // rows with a NaN or infinite rate or time
  long time_not_after = 0;   // rows whose time is not after the row before's (repeated or backwards)
};

struct Recording {
  std::string name;                  // e.g. the directory's name ("path_3")
  std::string source;                // the directory or file it was read from
  double sample_rate_hz = 0.0;
  int units = 0;
  long epochs = 0;
  std::vector<std::string> unit_names;  // one per unit (the format's names)
  /// The unit of the values, as SensorSpec::unit: "deg_s" (the units' gyros, angular rate) or
  /// "m_s2" (their accelerometers, specific force). A group replays only a recording in its unit.
  std::string unit = "deg_s";
  /// [k][u][a]: epoch k, unit u, axis a (x, y, z), in deg/s, or in m/s^2 when unit is "m_s2"
  /// (the loader converts; the name follows the plugin SDK's rule: *_deg_s is the group's unit).
  std::vector<double> rate_deg_s;
  /// [k][u]: 1 if unit u has a sample at epoch k (0: dropped; its rates are then 0).
  std::vector<std::uint8_t> present;
  std::vector<UnitLoadReport> report;  // one per unit
  double duration_s() const { return sample_rate_hz > 0 ? static_cast<double>(epochs) / sample_rate_hz : 0.0; }
  const double* at(long k, int u) const {
    return rate_deg_s.data() + (static_cast<std::size_t>(k) * static_cast<std::size_t>(units) + static_cast<std::size_t>(u)) * 3;
  }
  double* at(long k, int u) {
    return rate_deg_s.data() + (static_cast<std::size_t>(k) * static_cast<std::size_t>(units) + static_cast<std::size_t>(u)) * 3;
  }
  bool has(long k, int u) const {
    return present[static_cast<std::size_t>(k) * static_cast<std::size_t>(units) + static_cast<std::size_t>(u)] != 0;
  }
};

}  // namespace fdi
