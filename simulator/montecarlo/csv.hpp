#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace fdi::mc {

/// A plain CSV table (no quoting: the project's tables hold numbers and identifiers).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /// Column index by name, -1 if absent.
  int col(const std::string& name) const;
  const std::string& cell(std::size_t row, const std::string& name) const;
  std::string to_string() const;
};

CsvTable parse_csv(std::string_view text);
/// Empty string -> NaN; otherwise the number (throws std::invalid_argument when malformed).
double parse_number(const std::string& s);
/// One number as printf's format f writes it; NaN -> the empty cell.
std::string fmt(const char* f, double v);
/// Writes `text` to `path`, creating its directories; throws std::runtime_error when it cannot.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace fdi::mc
