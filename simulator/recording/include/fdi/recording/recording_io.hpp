#pragma once
// Reading multi-unit IMU logs into an fdi::Recording (core/simulation/.../recording.hpp), with
// the column mapping in config (configs/recordings/*.yaml), so that one-CSV-per-unit logs (the
// quadrotor dataset's paths), one wide CSV holding every unit, and raw Xsens DOT exports
// (rows matched across units by their SampleTimeFine clock) all load the same way.
// Files may be gzip-compressed (*.gz, read with zlib).
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/config/reader.hpp"
#include "fdi/config/wire_group.hpp"
#include "fdi/simulation/recording.hpp"

namespace fdi::recording {

/// How the rows of a unit are put on the epoch grid.
///
/// row: the units' files start at the same instant, so row i must stay epoch i in all of
///   them. Only the start-up zero rows every unit has are cut (the least count over the units);
///   a unit's further leading zero rows stay on the grid as absent (present = 0, counted in its
///   zero_rows, not as dropped). The grid ends with the shortest unit. A time column, if any,
///   must not go backwards and must span the rows at the format's rate (within 1 % + half a
///   period), else the file is not one row per epoch and loading fails.
/// timestamp: each unit's leading zero rows are not samples; t0 = the latest first sample over
///   the units; a row at time t takes epoch k = round((t - t0) * rate) if |t - t0 - k / rate| <
///   0.25 / rate, else it is out of grid; a second row for a taken epoch is a repeat (the first
///   is kept); the grid ends at the earliest last sample over the units; rows before t0 or
///   after the end count only as rows. An epoch without a row is dropped (present = 0).
/// In both, a time column whose values fit a uint32 counter is unwrapped: a fall by more than
/// 2^31 from the row before is a wrap at 2^32 (Xsens SampleTimeFine, us, every 71.6 min).
enum class Match {
  row,        // row i is epoch i (after skipped start-up rows); a time column, if any, is checked
  timestamp,  // the time column puts each row on the grid (t - t0) * rate: gaps are dropped
              // samples, a time already taken is a repeat, a time between epochs is rejected
};

/// Where one unit's three rate columns (and, optionally, its three accelerometer columns) are.
struct UnitColumns {
  std::string name;                 // unit name (matches the group's unit names when replayed)
  std::string file;                 // file name or glob inside the recording directory ("IMU_1.csv*")
  std::array<std::string, 3> rate;  // column names of x, y, z (angular rate; `columns:`)
  /// Column names of the specific force x, y, z (`specific_force_columns:`), or all "" when the
  /// format has none: a group of accelerometers then cannot replay it.
  std::array<std::string, 3> specific_force;
  std::string time;                 // time column name, or "" (row matching only)
  std::string source;               // file:line of the unit's entry in the format (for messages)
};

/// A recording format (the `recording_format:` top key of a file in configs/recordings/).
struct RecordingFormat {
  std::string name;
  std::string source;            // file:line it was read from (for messages)
  double sample_rate_hz = 0.0;
  Match match = Match::row;
  double time_to_s = 1.0;        // factor from the time column's unit to seconds (1e-6 for us)
  double rate_to_deg_s = 1.0;    // factor from the rate columns' unit to deg/s
  double specific_force_to_m_s2 = 1.0;  // factor from the specific force columns' unit to m/s^2
  bool skip_zero_rows = true;    // leading rows whose three values read are exactly 0 (start-up)
  char delimiter = ',';
  std::vector<UnitColumns> units;
  /// Every unit has specific force columns (the format can feed an accelerometer group).
  bool has_specific_force() const;
};

/// Data errors (a missing file or column, a bad number): what and where (file:line).
struct RecordingError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

RecordingFormat recording_format_from(const config::Node& c);     // value of `recording_format:`
RecordingFormat load_recording_format(const std::string& path);    // a format file
/// A format given as a path to a format file or inline (the value of a `format:` key).
RecordingFormat recording_format_ref(const config::Node& c);

/// Loads one recording: `path` is a directory (the format's files inside it) or, for a format
/// with one unit-file pattern shared by every unit (wide CSV), that file. `quantity` picks the
/// columns: the rates (`columns:`, in deg/s) or the specific force (`specific_force_columns:`,
/// in m/s^2); Recording::unit says which. Throws RecordingError (also for specific force from a
/// format that has no such columns).
Recording load_recording(const RecordingFormat& format, const std::string& path,
                         config::Quantity quantity = config::Quantity::angular_rate);

/// One entry of a `recordings:` list: its path (globs expanded, sorted) and format.
struct RecordingRef {
  std::string path;
  RecordingFormat format;
  std::string source;  // file:line of the entry
};
/// A `recordings:` list: each item a path (glob allowed: "horizontal/path_*"), resolved against
/// the config file's directory, or {path, format}; `default_format` (the `recording_format:` key
/// beside the list) applies to plain paths. Fails (file:line) on a pattern that matches nothing
/// and on a path without a format.
std::vector<RecordingRef> recordings_from(const config::Node& list, const std::optional<RecordingFormat>& default_format);

/// One line per unit: rows, start-up zero rows skipped, dropped, repeated, rejected.
std::string describe(const Recording& r);

}  // namespace fdi::recording
