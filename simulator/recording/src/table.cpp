#include "table.hpp"

#include <zlib.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>
#include <system_error>

#include "fdi/recording/recording_io.hpp"

namespace fdi::recording::detail {

namespace {

std::string_view trim(std::string_view s) {
  auto blank = [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

void split(std::string_view line, char delimiter, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = line.find(delimiter, start);
    if (end == std::string_view::npos) {
      out.push_back(line.substr(start));
      return;
    }
    out.push_back(line.substr(start, end - start));
    start = end + 1;
  }
}

[[noreturn]] void fail_at(const std::string& file, long line, const std::string& what) {
  throw RecordingError(file + ":" + std::to_string(line) + ": " + what);
}

// from_chars: locale-independent and exact; a leading '+' is allowed as strtod would. NaN and
// infinities ("nan", "inf", "Infinity", any case) are values: the caller flags them.
double number_at(const std::string& file, long line, const std::string& column, std::string_view field) {
  const std::string_view s = trim(field);
  std::string_view digits = s;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  if (s.empty()) fail_at(file, line, "column '" + column + "': empty value");
  double v = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range) fail_at(file, line, "column '" + column + "': number out of range '" + std::string(s) + "'");
  if (ec != std::errc() || end != digits.data() + digits.size())
    fail_at(file, line, "column '" + column + "': not a number '" + std::string(s) + "'");
  return v;
}

}  // namespace

std::string read_text(const std::string& file) {
  errno = 0;
  gzFile f = gzopen(file.c_str(), "rb");  // reads plain files unchanged
  if (f == nullptr)
    throw RecordingError(file + ": cannot open: " + (errno != 0 ? std::strerror(errno) : "out of memory"));
  gzbuffer(f, 1U << 17);
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const int n = gzread(f, buf, sizeof buf);
    if (n < 0) {
      int code = 0;
      const std::string msg = gzerror(f, &code);
      gzclose_r(f);
      throw RecordingError(file + ": cannot read: " + (code == Z_ERRNO ? std::strerror(errno) : msg));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  // zlib reports a gzip stream cut short only here, not as a read error
  const int status = gzclose_r(f);
  if (status == Z_BUF_ERROR) throw RecordingError(file + ": truncated gzip file (unexpected end of data)");
  if (status != Z_OK) throw RecordingError(file + ": cannot read (zlib error " + std::to_string(status) + ")");
  return text;
}

Table read_table(const std::string& file, char delimiter, const std::vector<ColumnRequest>& requests) {
  const std::string text = read_text(file);
  const std::string_view all(text);
  std::size_t pos = 0;
  long line_no = 0;
  auto next_line = [&](std::string_view& out) {
    if (pos >= all.size()) return false;
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    out = all.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    return true;
  };

  Table t;
  t.file = file;
  std::string_view line;
  bool have_header = false;
  while (next_line(line)) {
    if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 BOM
    if (!trim(line).empty()) {
      have_header = true;
      break;
    }
  }
  if (!have_header) throw RecordingError(file + ": empty file (no header line)");
  if (line.find('\0') != std::string_view::npos) fail_at(file, line_no, "not a text file (a NUL byte in the header)");
  t.header_line = line_no;

  std::vector<std::string_view> fields;
  split(line, delimiter, fields);
  std::vector<std::string> names;
  for (auto f : fields) names.emplace_back(trim(f));
  // Exports such as the Xsens DOT's end the header with a delimiter: trailing empty names are
  // not columns, and rows may carry matching empty trailing fields.
  std::size_t columns = names.size();
  while (columns > 0 && names[columns - 1].empty()) --columns;

  auto index_of = [&](const ColumnRequest& r, const std::string& name) {
    std::size_t found = columns;
    for (std::size_t i = 0; i < columns; ++i) {
      if (names[i] != name) continue;
      if (found != columns)
        fail_at(file, t.header_line, "column '" + name + "' (unit " + r.unit + ") appears more than once in the header");
      found = i;
    }
    if (found == columns) {
      std::string list;
      for (std::size_t i = 0; i < columns; ++i) list += (i ? ", " : "") + names[i];
      fail_at(file, t.header_line, "no column '" + name + "' (unit " + r.unit + "); the header has: " + list);
    }
    return found;
  };
  struct Wanted {
    std::size_t time = 0;
    bool has_time = false;
    std::array<std::size_t, 3> rate{};
  };
  std::vector<Wanted> wanted(requests.size());
  for (std::size_t u = 0; u < requests.size(); ++u) {
    for (std::size_t a = 0; a < 3; ++a) wanted[u].rate[a] = index_of(requests[u], requests[u].rate[a]);
    if (!requests[u].time.empty()) {
      wanted[u].has_time = true;
      wanted[u].time = index_of(requests[u], requests[u].time);
    }
  }
  t.units.resize(requests.size());
  const std::size_t guess = all.size() / (line.size() + 1) + 1;
  for (std::size_t u = 0; u < requests.size(); ++u) {
    t.units[u].rate.reserve(3 * guess);
    t.units[u].line.reserve(guess);
    t.units[u].non_finite.reserve(guess);
    if (wanted[u].has_time) t.units[u].time.reserve(guess);
  }

  while (next_line(line)) {
    if (trim(line).empty()) continue;
    split(line, delimiter, fields);
    if (fields.size() < columns)
      fail_at(file, line_no, std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns) +
                                 " (a cut or malformed row)");
    for (std::size_t i = columns; i < fields.size(); ++i)
      if (!trim(fields[i]).empty())
        fail_at(file, line_no, "more fields than the header's " + std::to_string(columns) + " ('" +
                                   std::string(trim(fields[i])) + "' in field " + std::to_string(i + 1) + ")");
    for (std::size_t u = 0; u < requests.size(); ++u) {
      UnitRows& rows = t.units[u];
      bool finite = true;
      for (std::size_t a = 0; a < 3; ++a) {
        rows.rate.push_back(number_at(file, line_no, requests[u].rate[a], fields[wanted[u].rate[a]]));
        finite = finite && std::isfinite(rows.rate.back());
      }
      if (wanted[u].has_time) {
        rows.time.push_back(number_at(file, line_no, requests[u].time, fields[wanted[u].time]));
        finite = finite && std::isfinite(rows.time.back());
      }
      rows.line.push_back(line_no);
      rows.non_finite.push_back(finite ? 0 : 1);
    }
  }
  if (t.units.empty() || t.units.front().line.empty()) fail_at(file, t.header_line, "no data rows after the header");
  return t;
}

}  // namespace fdi::recording::detail
