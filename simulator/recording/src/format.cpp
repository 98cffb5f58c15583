// The `recording_format:` schema (configs/recordings/*.yaml), through the generic reader.
#include <array>
#include <optional>
#include <set>
#include <string>

#include "fdi/model/units.hpp"
#include "fdi/recording/recording_io.hpp"

namespace fdi::recording {

namespace {

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// A column name as the CSV header is compared: trimmed, and not empty.
std::string column_name(const config::Node& n) {
  const std::string s = trimmed(n.text());
  if (s.empty()) n.fail("a column name cannot be empty");
  return s;
}

std::string where(const config::Node& n) { return n.source().file + ":" + std::to_string(n.line()); }

// [x, y, z]: three distinct column names, none the time column nor one of `taken` (the unit's
// other quantity).
void three_columns(const config::Node& columns, const std::string& time_column, const std::array<std::string, 3>& taken,
                   std::array<std::string, 3>& out) {
  const std::vector<config::Node> cols = columns.items();
  if (cols.size() != 3) columns.fail("expected [x, y, z]: three column names, got " + std::to_string(cols.size()));
  for (std::size_t a = 0; a < 3; ++a) {
    out[a] = column_name(cols[a]);
    for (std::size_t b = 0; b < a; ++b)
      if (out[b] == out[a]) cols[a].fail("column '" + out[a] + "' is used for two axes");
    if (out[a] == time_column) cols[a].fail("column '" + out[a] + "' is the time column");
    for (const std::string& t : taken)
      if (out[a] == t) cols[a].fail("column '" + out[a] + "' is one of the unit's rate columns");
  }
}

}  // namespace

RecordingFormat recording_format_from(const config::Node& c) {
  c.require_map();
  c.allow_only({"name", "sample_rate_hz", "match", "time_column", "time_unit", "rate_unit", "specific_force_unit",
                "skip_zero_rows", "delimiter", "units"});
  RecordingFormat f;
  f.source = where(c);
  {
    const config::Node n = c.at("name");
    f.name = trimmed(n.text());
    if (f.name.empty()) n.fail("the format needs a name");
  }
  f.sample_rate_hz = c.at("sample_rate_hz").positive();
  {
    const config::Node n = c.at("match");
    const std::string m = n.text();
    if (m == "row")
      f.match = Match::row;
    else if (m == "timestamp")
      f.match = Match::timestamp;
    else
      n.fail("expected row or timestamp, got '" + m + "'");
  }
  std::string time_column;
  if (auto n = c.opt("time_column")) time_column = column_name(*n);
  if (auto n = c.opt("time_unit")) {
    if (time_column.empty()) n->fail("time_unit without a time_column");
    const std::string u = n->text();
    if (u == "s")
      f.time_to_s = 1.0;
    else if (u == "ms")
      f.time_to_s = 1e-3;
    else if (u == "us")
      f.time_to_s = 1e-6;
    else if (u == "ns")
      f.time_to_s = 1e-9;
    else
      n->fail("expected s, ms, us or ns, got '" + u + "'");
  } else if (!time_column.empty()) {
    c.fail_key("time_unit", "missing required key (the time column's unit: s, ms, us or ns)");
  }
  if (f.match == Match::timestamp && time_column.empty())
    c.fail_key("time_column", "missing required key: match: timestamp puts each row on the grid by its time");
  {
    const config::Node n = c.at("rate_unit");
    const std::string u = n.text();
    if (u == "deg_s")
      f.rate_to_deg_s = 1.0;
    else if (u == "rad_s")
      f.rate_to_deg_s = units::rad_to_deg(1.0);
    else
      n.fail("expected deg_s or rad_s, got '" + u + "'");
  }
  std::optional<config::Node> force_unit = c.opt("specific_force_unit");
  if (force_unit) {
    const std::string u = force_unit->text();
    if (u == "m_s2")
      f.specific_force_to_m_s2 = 1.0;
    else if (u == "g")
      f.specific_force_to_m_s2 = units::kStandardGravity_m_s2;
    else
      force_unit->fail("expected m_s2 or g, got '" + u + "'");
  }
  if (auto n = c.opt("skip_zero_rows")) f.skip_zero_rows = n->boolean();
  if (auto n = c.opt("delimiter")) {
    const std::string d = n->text();
    // a space would clash with the trimming of fields; quotes are not parsed
    if (d.size() != 1 || d[0] == ' ' || d[0] == '"' || d[0] == '\n' || d[0] == '\r')
      n->fail("expected one character such as ',', ';' or a tab, got '" + d + "'");
    f.delimiter = d[0];
  }

  const config::Node units = c.at("units");
  const std::vector<config::Node> items = units.items();
  if (items.empty()) units.fail("the format needs at least one unit");
  std::set<std::string> names;
  for (const config::Node& item : items) {
    item.require_map();
    item.allow_only({"name", "file", "columns", "specific_force_columns"});
    UnitColumns u;
    u.source = where(item);
    const config::Node name = item.at("name");
    u.name = trimmed(name.text());
    if (u.name.empty()) name.fail("a unit needs a name");
    if (!names.insert(u.name).second) name.fail("unit '" + u.name + "' is named twice");
    const config::Node file = item.at("file");
    u.file = trimmed(file.text());
    if (u.file.empty()) file.fail("a unit needs a file name or pattern");
    if (u.file.find('/') != std::string::npos)
      file.fail("a file name or pattern inside the recording's directory, without '/': '" + u.file + "'");
    three_columns(item.at("columns"), time_column, {}, u.rate);
    if (auto sf = item.opt("specific_force_columns")) {
      if (!force_unit)
        c.fail_key("specific_force_unit", "missing required key: unit '" + u.name +
                                              "' has specific_force_columns (their unit: m_s2 or g)");
      three_columns(*sf, time_column, u.rate, u.specific_force);
    }
    u.time = time_column;
    f.units.push_back(std::move(u));
  }
  return f;
}

bool RecordingFormat::has_specific_force() const {
  for (const UnitColumns& u : units)
    if (u.specific_force[0].empty()) return false;
  return !units.empty();
}

RecordingFormat load_recording_format(const std::string& path) {
  return recording_format_from(config::Document::load(path).top("recording_format"));
}

RecordingFormat recording_format_ref(const config::Node& c) {
  if (const auto path = c.file_reference("recording format")) return load_recording_format(*path);
  return recording_format_from(c);
}

}  // namespace fdi::recording
