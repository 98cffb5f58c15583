// `recordings:` lists (paths and globs against the config file's directory) and describe().
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "fdi/recording/recording_io.hpp"

namespace fdi::recording {

namespace fs = std::filesystem;

namespace {

bool digit(char ch) { return std::isdigit(static_cast<unsigned char>(ch)) != 0; }

// "path_2" before "path_10": runs of digits compare as numbers.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      while (i + 1 < ie && a[i] == '0') ++i;
      while (j + 1 < je && b[j] == '0') ++j;
      if (ie - i != je - j) return ie - i < je - j;
      const int c = a.compare(i, ie - i, b, j, je - j);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;  // equal as numbers ("07" and "7"): any fixed order
}

// The config's own directory may hold glob characters: only the written pattern may glob.
std::string glob_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '*' || ch == '?' || ch == '[' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}

std::vector<std::string> expand(const config::Node& where, const std::string& rel) {
  const std::string full = where.resolve(rel);
  if (rel.find_first_of("*?[") == std::string::npos) {
    std::error_code ec;
    if (!fs::exists(full, ec)) where.fail("recording '" + rel + "' not found (looked for " + full + ")");
    return {full};
  }
  const std::string pattern =
      fs::path(rel).is_absolute() ? rel : glob_escape(where.source().dir) + "/" + rel;
  glob_t g{};
  const int rc = glob(pattern.c_str(), GLOB_NOSORT, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0)
    for (std::size_t i = 0; i < g.gl_pathc; ++i) out.push_back(fs::path(g.gl_pathv[i]).lexically_normal().string());
  globfree(&g);
  if (rc == GLOB_NOMATCH || (rc == 0 && out.empty()))
    where.fail("no recording matches '" + rel + "' (looked for " + full + ")");
  if (rc != 0) where.fail("cannot expand '" + rel + "' (a directory on the way cannot be read)");
  std::sort(out.begin(), out.end(), natural_less);
  return out;
}

}  // namespace

std::vector<RecordingRef> recordings_from(const config::Node& list, const std::optional<RecordingFormat>& default_format) {
  std::vector<RecordingRef> out;
  const std::vector<config::Node> items = list.items();
  if (items.empty()) list.fail("the list of recordings is empty");
  for (const config::Node& item : items) {
    config::Node path_node = item;
    std::optional<RecordingFormat> format = default_format;
    if (item.is_map()) {
      item.allow_only({"path", "format"});
      path_node = item.at("path");
      if (auto f = item.opt("format")) format = recording_format_ref(*f);
    } else if (!item.is_scalar()) {
      item.fail("expected a path or {path, format}");
    }
    const std::string rel = path_node.text();
    if (rel.empty()) path_node.fail("an empty path");
    if (!format) item.fail("no format for '" + rel + "': give {path, format}, or a recording_format: key beside the list");
    const std::string source = item.source().file + ":" + std::to_string(item.line());
    for (std::string& p : expand(path_node, rel)) out.push_back({std::move(p), *format, source});
  }
  return out;
}

std::string describe(const Recording& r) {
  char head[160];
  std::snprintf(head, sizeof head, ": %d units, %ld epochs at %.6g Hz (%.2f s), from ", r.units, r.epochs,
                r.sample_rate_hz, r.duration_s());
  std::string s = r.name + head + r.source + "\n";
  const std::size_t units = static_cast<std::size_t>(std::max(r.units, 0));
  for (std::size_t u = 0; u < units; ++u) {
    long on_grid = 0;
    for (long k = 0; k < r.epochs; ++k) {
      const std::size_t i = static_cast<std::size_t>(k) * units + u;
      if (i < r.present.size() && r.present[i] != 0) ++on_grid;
    }
    const UnitLoadReport rep = u < r.report.size() ? r.report[u] : UnitLoadReport{};
    // what no other count covers: rows before the last unit started or after the first ended
    const long outside = rep.rows - on_grid - rep.zero_rows - rep.repeated - rep.out_of_grid - rep.non_finite - rep.time_not_after;
    const std::string name = u < r.unit_names.size() ? r.unit_names[u] : "unit " + std::to_string(u);
    char line[400];
    std::snprintf(line, sizeof line,
                  "  %s: %ld rows, %ld on the grid; not used: %ld start-up zero, %ld repeated, %ld out of grid, "
                  "%ld outside the common span; bad samples: %ld non-finite, %ld time not after the last; %ld epochs dropped",
                  name.c_str(), rep.rows, on_grid, rep.zero_rows, rep.repeated, rep.out_of_grid, outside, rep.non_finite,
                  rep.time_not_after, rep.dropped);
    s += line;
    // row matching keeps a unit's extra start-up rows on the grid, absent
    const long absent = r.epochs - on_grid;
    if (absent != rep.dropped) s += ", " + std::to_string(absent - rep.dropped) + " absent (start-up)";
    s += " (" + rep.file + ")\n";
  }
  return s;
}

}  // namespace fdi::recording
