#pragma once
// Reading the columns a format names out of one CSV file (plain or gzip): internal to
// fdi_recording. One file may serve several units (a wide CSV): it is read once.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fdi::recording::detail {

/// The columns one unit takes from a file.
struct ColumnRequest {
  std::string unit;                 // for messages
  std::array<std::string, 3> rate;  // x, y, z column names
  std::string time;                 // "" for none
};

/// One unit's rows as written (no unit conversion, nothing skipped).
struct UnitRows {
  std::vector<double> time;  // raw time values (empty without a time column)
  std::vector<double> rate;  // 3 per row, raw
  std::vector<long> line;    // 1-based line of each row in the file
  /// 1 where one of the row's values for this unit is NaN or infinite (a sensor's bad sample,
  /// as on the wire: the loader counts it and leaves its epoch absent; the values are kept).
  std::vector<std::uint8_t> non_finite;
};

struct Table {
  std::string file;
  long header_line = 0;
  std::vector<UnitRows> units;  // one per request, same order
};

/// The whole file as text: gzip (recognised by its magic bytes, not by the name) or plain.
std::string read_text(const std::string& file);

/// Reads `file`: the first non-empty line is the header (names trimmed of spaces); every
/// non-empty line after it is a row. Throws RecordingError "file:line: what" (a NaN or an
/// infinity is a value, flagged in UnitRows::non_finite; text that is no number throws).
Table read_table(const std::string& file, char delimiter, const std::vector<ColumnRequest>& requests);

}  // namespace fdi::recording::detail
