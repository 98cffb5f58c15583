// load_recording: find each unit's file, read its columns, put the rows on one epoch grid.
#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <system_error>

#include "fdi/recording/recording_io.hpp"
#include "table.hpp"

namespace fdi::recording {

namespace fs = std::filesystem;

namespace {

constexpr double kCounterSpan = 4294967296.0;  // 2^32: a uint32 time counter (Xsens SampleTimeFine, us)
constexpr double kHalfSpan = kCounterSpan / 2.0;

bool counter_value(double raw) { return raw >= 0.0 && raw < kCounterSpan; }

// One unit's rows, times unwrapped, with the unit's file for messages.
struct UnitData {
  std::string file;
  detail::UnitRows rows;
  long lead_zero = 0;  // leading rows whose three values (of the quantity read) are exactly 0
  /// 1: a row whose time is not after the last good row's (repeated or backwards, after
  /// unwrapping). A bad sample, as on the wire: skipped, counted (UnitLoadReport::time_not_after).
  std::vector<std::uint8_t> time_not_after;
  bool zero(std::size_t i) const {
    return rows.rate[3 * i] == 0.0 && rows.rate[3 * i + 1] == 0.0 && rows.rate[3 * i + 2] == 0.0;  // the columns read
  }
  bool non_finite(std::size_t i) const { return rows.non_finite[i] != 0; }
  bool bad(std::size_t i) const { return non_finite(i) || (!time_not_after.empty() && time_not_after[i] != 0); }
  long count() const { return static_cast<long>(rows.line.size()); }
};

// Flags the rows whose time is not after the last good row's (a NaN time is non_finite).
void flag_time_not_after(UnitData& d) {
  const auto& t = d.rows.time;
  d.time_not_after.assign(t.size(), 0);
  bool have = false;
  double last = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (d.non_finite(i)) continue;
    if (have && !(t[i] > last)) {
      d.time_not_after[i] = 1;
      continue;
    }
    have = true;
    last = t[i];
  }
}

// Counts the bad rows in [from, to) into rep.
void count_bad(const UnitData& d, std::size_t from, std::size_t to, UnitLoadReport& rep) {
  for (std::size_t i = from; i < std::min(to, d.rows.line.size()); ++i) {
    if (d.non_finite(i)) ++rep.non_finite;
    else if (!d.time_not_after.empty() && d.time_not_after[i] != 0) ++rep.time_not_after;
  }
}

// A time column whose values fit a uint32 counter is unwrapped: a value that falls by more than
// half the counter's span from the row before has wrapped (2^32 is added from there on). No real
// log steps back by 2^31 of its unit, and a column in s or ns since an epoch never fits.
void unwrap(std::vector<double>& t) {
  double offset = 0.0;
  double prev_raw = 0.0;
  bool have_prev = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double raw = t[i];
    if (!std::isfinite(raw)) continue;  // a bad sample's time: it neither wraps nor unwraps
    if (have_prev && counter_value(raw) && counter_value(prev_raw)) {
      if (raw < prev_raw - kHalfSpan)
        offset += kCounterSpan;
      else if (raw > prev_raw + kHalfSpan && offset >= kCounterSpan)
        offset -= kCounterSpan;  // a late row from before the wrap
    }
    prev_raw = raw;
    have_prev = true;
    t[i] = raw + offset;
  }
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string where(const UnitData& d, std::size_t i) { return d.file + ":" + std::to_string(d.rows.line[i]); }

// The files of each unit: inside `path` when it is a directory, or `path` itself for a format
// whose units all read one file (a wide CSV).
std::vector<std::string> unit_files(const RecordingFormat& format, const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  std::vector<std::string> files;
  if (fs::is_directory(st)) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      std::error_code fec;
      if (e.is_regular_file(fec)) names.push_back(e.path().filename().string());
    }
    if (ec) throw RecordingError(path + ": cannot list the directory: " + ec.message());
    std::sort(names.begin(), names.end());
    for (const UnitColumns& u : format.units) {
      std::vector<std::string> hits;
      for (const std::string& n : names)
        if (fnmatch(u.file.c_str(), n.c_str(), FNM_PERIOD) == 0) hits.push_back(n);
      if (hits.empty())
        throw RecordingError(u.source + ": unit '" + u.name + "': no file in " + path + " matches '" + u.file + "'");
      if (hits.size() > 1) {
        std::string list;
        for (const auto& h : hits) list += (list.empty() ? "" : ", ") + h;
        throw RecordingError(u.source + ": unit '" + u.name + "': '" + u.file + "' matches " +
                             std::to_string(hits.size()) + " files in " + path + ": " + list);
      }
      files.push_back((fs::path(path) / hits.front()).string());
    }
    return files;
  }
  if (fs::is_regular_file(st)) {
    for (const UnitColumns& u : format.units)
      if (u.file != format.units.front().file)
        throw RecordingError(path + ": a file, but format '" + format.name + "' (" + format.source +
                             ") reads one file per unit: give the directory that holds them");
    return std::vector<std::string>(format.units.size(), path);
  }
  throw RecordingError(path + ": no such file or directory");
}

std::string recording_name(const std::string& path) {
  fs::path p = fs::path(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::string n = p.filename().string();
  if (fs::is_regular_file(path)) n = n.substr(0, n.find('.'));  // flight.csv.gz -> flight
  return n.empty() ? path : n;
}

// The quantity read: its unit in the Recording and the factor from the columns' unit to it.
struct Picked {
  const char* unit;  // Recording::unit
  double to_unit;
};

Recording make_recording(const RecordingFormat& format, const std::string& path, long epochs, const Picked& q) {
  Recording r;
  r.unit = q.unit;
  r.name = recording_name(path);
  r.source = path;
  r.sample_rate_hz = format.sample_rate_hz;
  r.units = static_cast<int>(format.units.size());
  r.epochs = epochs;
  for (const auto& u : format.units) r.unit_names.push_back(u.name);
  const std::size_t cells = static_cast<std::size_t>(epochs) * format.units.size();
  r.rate_deg_s.assign(cells * 3, 0.0);
  r.present.assign(cells, 0);
  r.report.resize(format.units.size());
  return r;
}

void place(Recording& r, const Picked& q, const UnitData& d, long k, int u, std::size_t row) {
  double* w = r.at(k, u);
  for (std::size_t a = 0; a < 3; ++a) w[a] = d.rows.rate[3 * row + a] * q.to_unit;
  r.present[static_cast<std::size_t>(k) * static_cast<std::size_t>(r.units) + static_cast<std::size_t>(u)] = 1;
}

// Row matching. The units' files are taken to start at the same instant, so row i must stay
// epoch i in all of them: only the start-up zero rows that every unit has are cut (the least
// number over the units). A unit's further leading zero rows stay on the grid as absent
// (present = 0) and are counted as its zero_rows. The grid ends with the shortest unit.
Recording match_rows(const RecordingFormat& format, const std::string& path, std::vector<UnitData>& data,
                     const Picked& q) {
  long common = 0;
  if (format.skip_zero_rows) {
    common = data.front().lead_zero;
    for (const auto& d : data) common = std::min(common, d.lead_zero);
  }
  std::size_t shortest = 0;
  for (std::size_t u = 1; u < data.size(); ++u)
    if (data[u].count() < data[shortest].count()) shortest = u;
  const long epochs = data[shortest].count() - common;
  if (epochs <= 0)
    throw RecordingError(data[shortest].file + ": only start-up zero rows (" +
                         std::to_string(data[shortest].count()) + "), no samples");

  // The time column, if any, must fit "row i is epoch i": spanning the rows at the format's rate
  // (a file with gaps or at another rate wants match: timestamp). A row whose time repeats or
  // goes back, or that has a NaN or infinite value, is a bad sample: its epoch stays absent.
  for (auto& d : data) {
    if (d.rows.time.empty()) continue;
    const auto& t = d.rows.time;
    std::size_t first = static_cast<std::size_t>(common);
    std::size_t last = t.size() - 1;
    while (first < last && d.bad(first)) ++first;
    while (last > first && d.bad(last)) --last;
    if (last > first) {
      const double span_s = (t[last] - t[first]) * format.time_to_s;
      const double expected_s = static_cast<double>(last - first) / format.sample_rate_hz;
      if (std::abs(span_s - expected_s) > 0.01 * expected_s + 0.5 / format.sample_rate_hz)
        throw RecordingError(where(d, last) + ": the time column spans " + fmt(span_s) + " s over " +
                             std::to_string(last - first + 1) + " rows, " + fmt(expected_s) + " s at " +
                             fmt(format.sample_rate_hz) + " Hz: rows are not one per epoch (match: timestamp?)");
    }
  }

  Recording r = make_recording(format, path, epochs, q);
  for (std::size_t u = 0; u < data.size(); ++u) {
    const UnitData& d = data[u];
    UnitLoadReport& rep = r.report[u];
    rep.file = d.file;
    rep.rows = d.count();
    rep.zero_rows = format.skip_zero_rows ? d.lead_zero : 0;
    for (long k = 0; k < epochs; ++k) {
      const long row = common + k;
      if (format.skip_zero_rows && row < d.lead_zero) continue;  // this unit still starting up
      if (d.bad(static_cast<std::size_t>(row))) continue;         // counted below; the epoch absent
      place(r, q, d, k, static_cast<int>(u), static_cast<std::size_t>(row));
    }
    count_bad(d, static_cast<std::size_t>(common), static_cast<std::size_t>(common + epochs), rep);
    rep.dropped = rep.non_finite + rep.time_not_after;  // their epochs, absent
  }
  return r;
}

// Timestamp matching: t0 is the latest first sample (after start-up zero rows) over the units,
// epoch k is at t0 + k / rate, a row within a quarter period of an epoch takes it; the grid ends
// at the earliest last sample. Rows outside [t0, end] are not counted as anything but rows.
Recording match_timestamps(const RecordingFormat& format, const std::string& path, std::vector<UnitData>& data,
                           const Picked& q) {
  std::vector<std::size_t> first(data.size());
  for (std::size_t u = 0; u < data.size(); ++u) {
    UnitData& d = data[u];
    first[u] = format.skip_zero_rows ? static_cast<std::size_t>(d.lead_zero) : 0;
    while (first[u] < d.rows.line.size() && d.bad(first[u])) ++first[u];  // counted with the others
    if (first[u] >= d.rows.line.size())
      throw RecordingError(d.file + ": only start-up zero rows (" + std::to_string(d.count()) + "), no samples");
  }
  // Units whose clocks are uint32 counters may have started on either side of a wrap: bring
  // each unit's first sample within half the counter's span of the first unit's.
  const double ref = data.front().rows.time[first.front()];
  for (std::size_t u = 1; u < data.size(); ++u) {
    auto& t = data[u].rows.time;
    const double t_first = t[first[u]];
    if (!counter_value(ref) || !counter_value(t_first)) continue;
    double shift = 0.0;
    if (t_first < ref - kHalfSpan) shift = kCounterSpan;
    if (t_first > ref + kHalfSpan) shift = -kCounterSpan;
    if (shift != 0.0)
      for (double& v : t) v += shift;
  }

  double t0 = 0.0;
  for (std::size_t u = 0; u < data.size(); ++u) t0 = u == 0 ? data[u].rows.time[first[u]] : std::max(t0, data[u].rows.time[first[u]]);
  const double per_raw = format.time_to_s * format.sample_rate_hz;  // epochs per raw time unit
  long end = -1;
  std::size_t ends_first = 0;
  for (std::size_t u = 0; u < data.size(); ++u) {
    const UnitData& d = data[u];
    double last = d.rows.time[first[u]];
    for (std::size_t i = first[u]; i < d.rows.time.size(); ++i)
      if (!d.bad(i)) last = std::max(last, d.rows.time[i]);
    const long e = std::lround((last - t0) * per_raw);
    if (u == 0 || e < end) {
      end = e;
      ends_first = u;
    }
  }
  if (end < 0)
    throw RecordingError(data[ends_first].file + ": its samples end before another unit's begin (" + fmt(t0) +
                         "): the units do not overlap in time");

  Recording r = make_recording(format, path, end + 1, q);
  for (std::size_t u = 0; u < data.size(); ++u) {
    const UnitData& d = data[u];
    UnitLoadReport& rep = r.report[u];
    rep.file = d.file;
    rep.rows = d.count();
    rep.zero_rows = static_cast<long>(first[u]);
    long placed = 0;
    count_bad(d, first[u], d.rows.line.size(), rep);
    for (std::size_t i = first[u]; i < d.rows.time.size(); ++i) {
      if (d.bad(i)) continue;  // counted above
      const double x = (d.rows.time[i] - t0) * per_raw;
      if (x < -0.5 || x > static_cast<double>(end) + 0.5) continue;  // outside the common span
      const long k = std::lround(x);
      if (std::abs(x - static_cast<double>(k)) >= 0.25) {
        ++rep.out_of_grid;
      } else if (r.has(k, static_cast<int>(u))) {
        ++rep.repeated;
      } else {
        place(r, q, d, k, static_cast<int>(u), i);
        ++placed;
      }
    }
    rep.dropped = r.epochs - placed;
  }
  return r;
}

}  // namespace

Recording load_recording(const RecordingFormat& format, const std::string& path, config::Quantity quantity) {
  if (format.units.empty()) throw RecordingError(format.source + ": format '" + format.name + "' has no units");
  const bool force = quantity == config::Quantity::specific_force;
  if (force)
    for (const auto& u : format.units)
      if (u.specific_force[0].empty())
        throw RecordingError(u.source + ": unit '" + u.name + "' of format '" + format.name +
                             "' has no specific_force_columns: an accelerometer group cannot replay it");
  const Picked q = force ? Picked{"m_s2", format.specific_force_to_m_s2} : Picked{"deg_s", format.rate_to_deg_s};
  if (!(format.sample_rate_hz > 0.0)) throw RecordingError(format.source + ": format '" + format.name + "' has no sample rate");
  if (format.match == Match::timestamp)
    for (const auto& u : format.units)
      if (u.time.empty()) throw RecordingError(u.source + ": unit '" + u.name + "': match: timestamp needs a time column");
  const std::vector<std::string> files = unit_files(format, path);

  // read each file once, with the columns of every unit it serves
  std::vector<UnitData> data(format.units.size());
  std::map<std::string, std::vector<std::size_t>> by_file;
  for (std::size_t u = 0; u < files.size(); ++u) by_file[files[u]].push_back(u);
  for (const auto& [file, us] : by_file) {
    std::vector<detail::ColumnRequest> req;
    for (std::size_t u : us) {
      const UnitColumns& c = format.units[u];
      req.push_back({c.name, force ? c.specific_force : c.rate, c.time});
    }
    detail::Table t = detail::read_table(file, format.delimiter, req);
    for (std::size_t i = 0; i < us.size(); ++i) {
      data[us[i]].file = file;
      data[us[i]].rows = std::move(t.units[i]);
    }
  }
  for (UnitData& d : data) {
    unwrap(d.rows.time);
    if (!d.rows.time.empty()) flag_time_not_after(d);
    while (d.lead_zero < d.count() && d.zero(static_cast<std::size_t>(d.lead_zero))) ++d.lead_zero;
  }
  return format.match == Match::row ? match_rows(format, path, data, q) : match_timestamps(format, path, data, q);
}

}  // namespace fdi::recording
