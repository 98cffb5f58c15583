#include <catch2/catch.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fdi/config/reader.hpp"
#include "fdi/model/units.hpp"
#include "fdi/recording/recording_io.hpp"
#include "validate_config.hpp"

using namespace fdi;
using namespace fdi::recording;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::StartsWith;

namespace {
const std::string kData = std::string(FDI_TEST_DATA_DIR) + "/recordings";
const std::string kFormats = std::string(FDI_SOURCE_DIR) + "/configs/recordings";
const std::string kMimu = std::string(FDI_SOURCE_DIR) + "/data/quadrotor-mimu";

RecordingFormat paths_format() { return load_recording_format(kFormats + "/quadrotor_mimu_paths.yaml"); }
RecordingFormat dot_format() { return load_recording_format(kFormats + "/xsens_dot_raw.yaml"); }

// A one-unit format for the files in errors/ (columns t, wx, wy, wz).
RecordingFormat one_unit(const std::string& match = "row") {
  const std::string yaml =
      "recording_format:\n"
      "  name: one\n"
      "  sample_rate_hz: 100\n"
      "  match: " + match + "\n"
      "  time_column: t\n"
      "  time_unit: s\n"
      "  rate_unit: deg_s\n"
      "  units:\n"
      "    - {name: u, file: x.csv, columns: [wx, wy, wz]}\n";
  return recording_format_from(config::Document::parse(yaml, "one.yaml").top("recording_format"));
}

/// Runs f, which must throw RecordingError, and returns its message.
template <class F>
std::string recording_error(F&& f) {
  try {
    f();
  } catch (const RecordingError& e) {
    return e.what();
  }
  FAIL("no RecordingError was thrown");
  return "";
}

template <class F>
config::ConfigError config_error(F&& f) {
  try {
    f();
  } catch (const config::ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError was thrown");
  return config::ConfigError("", 0, "", "");
}

// 1-based line of the first line of `file` containing `text`.
int line_of(const std::string& file, const std::string& text) {
  std::ifstream in(file);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (l.find(text) != std::string::npos) return n;
  return 0;
}

RecordingFormat format_yaml(const std::string& body, const std::string& file = "f.yaml") {
  return recording_format_from(config::Document::parse("recording_format:\n" + body, file).top("recording_format"));
}

const std::string kGoodBody =
    "  name: g\n"                                        // 2
    "  sample_rate_hz: 100\n"                            // 3
    "  match: timestamp\n"                               // 4
    "  time_column: t\n"                                 // 5
    "  time_unit: ms\n"                                  // 6
    "  rate_unit: rad_s\n"                               // 7
    "  units:\n"                                         // 8
    "    - {name: a, file: x.csv, columns: [ax, ay, az]}\n"  // 9
    "    - {name: b, file: x.csv, columns: [bx, by, bz]}\n";  // 10
}  // namespace

SCENARIO("the per-path layout: one CSV per unit, gzip or plain, row i is epoch i", "[recording]") {
  GIVEN("the quadrotor paths format and a path whose IMU_1 and IMU_3 are gzip, IMU_4 one row longer") {
    const RecordingFormat f = paths_format();
    REQUIRE(f.units.size() == 4);
    REQUIRE(f.match == Match::row);
    WHEN("it is loaded") {
      const Recording r = load_recording(f, kData + "/mimu_path");
      THEN("every unit's rows are on the grid in deg/s, the longer unit trimmed") {
        CHECK(r.name == "mimu_path");
        CHECK(r.units == 4);
        CHECK(r.epochs == 6);
        CHECK(r.sample_rate_hz == 120.0);
        CHECK(r.unit_names == std::vector<std::string>{"imu1", "imu2", "imu3", "imu4"});
        for (int u = 0; u < 4; ++u)
          for (long k = 0; k < 6; ++k) {
            const double base = 10.0 * (u + 1) + static_cast<double>(k);
            REQUIRE(r.has(k, u));
            CHECK(r.at(k, u)[0] == base);
            CHECK(r.at(k, u)[1] == -base - 0.5);
            CHECK(r.at(k, u)[2] == 0.25 * (u + 1));
          }
        CHECK_THAT(r.report[0].file, EndsWith("IMU_1.csv.gz"));
        CHECK_THAT(r.report[1].file, EndsWith("IMU_2.csv"));
        CHECK(r.report[3].rows == 7);
        CHECK(r.report[3].dropped == 0);
        const std::string d = describe(r);
        CHECK_THAT(d, Contains("imu4: 7 rows, 6 on the grid; not used: 0 start-up zero, 0 repeated, 0 out of grid, "
                               "1 outside the common span; bad samples: 0 non-finite, 0 time not after the last; 0 epochs dropped"));
        CHECK_THAT(d, StartsWith("mimu_path: 4 units, 6 epochs at 120 Hz"));
      }
    }
  }
  GIVEN("a path where every unit starts with one all-zero row and imu3 with two") {
    WHEN("it is loaded") {
      const Recording r = load_recording(paths_format(), kData + "/zero_rows");
      THEN("only the shared zero row is cut; imu3's second one stays on the grid, absent") {
        CHECK(r.epochs == 5);
        for (int u = 0; u < 4; ++u) {
          CHECK(r.report[u].zero_rows == (u == 2 ? 2 : 1));
          CHECK(r.has(0, u) == (u != 2));
          CHECK(r.has(1, u));
          CHECK(r.at(1, u)[0] == 10.0 * (u + 1) + 2.0);  // file row 2 on every unit: same instant
        }
        CHECK(r.at(0, 2)[0] == 0.0);
        CHECK_THAT(describe(r), Contains("imu3: 6 rows, 4 on the grid; not used: 2 start-up zero") &&
                                    Contains("0 epochs dropped, 1 absent (start-up)"));
      }
    }
    WHEN("skip_zero_rows is off") {
      RecordingFormat f = paths_format();
      f.skip_zero_rows = false;
      const Recording r = load_recording(f, kData + "/zero_rows");
      THEN("the zero rows are samples") {
        CHECK(r.epochs == 6);
        CHECK(r.has(0, 0));
        CHECK(r.report[0].zero_rows == 0);
      }
    }
  }
  GIVEN("a directory where two files match IMU_1.csv*") {
    THEN("loading fails, naming the unit's line in the format and the files") {
      const std::string msg = recording_error([] { load_recording(paths_format(), kData + "/ambiguous"); });
      const int line = line_of(kFormats + "/quadrotor_mimu_paths.yaml", "name: imu1");
      REQUIRE(line > 0);
      CHECK_THAT(msg, Contains("quadrotor_mimu_paths.yaml:" + std::to_string(line) + ": unit 'imu1': 'IMU_1.csv*' matches 2 files") &&
                          Contains("IMU_1.csv, IMU_1.csv.gz"));
    }
  }
  GIVEN("a directory without the units' files") {
    THEN("loading fails, naming the unit's line in the format") {
      const std::string msg = recording_error([] { load_recording(paths_format(), kData + "/errors"); });
      const int line = line_of(kFormats + "/quadrotor_mimu_paths.yaml", "name: imu1");
      CHECK_THAT(msg, Contains("quadrotor_mimu_paths.yaml:" + std::to_string(line) +
                               ": unit 'imu1': no file in " + kData + "/errors matches 'IMU_1.csv*'"));
    }
  }
}

SCENARIO("a raw Xsens DOT session is matched by SampleTimeFine across the 2^32 us wrap", "[recording]") {
  // The fixture numbers samples k on the 8333 us grid; the clock wraps between k = 3 and 4.
  GIVEN("dot1 (gz), dot2 and dot7 starting before the wrap, dot4 after it with two zero rows and a repeat "
        "of sample 9, dot2 dropping sample 8, dot7 ending first (k = 14) with a row between epochs") {
    const RecordingFormat f = dot_format();
    REQUIRE(f.match == Match::timestamp);
    WHEN("it is loaded") {
      const Recording r = load_recording(f, kData + "/dot_session");
      THEN("the grid runs from dot4's first sample (k = 6) to dot7's last, every row counted") {
        CHECK(r.unit_names == std::vector<std::string>{"dot1", "dot2", "dot4", "dot7"});
        CHECK(r.epochs == 9);
        // dot4's repeat of sample 9 is at the same time: a time not after the last (a bad sample)
        const long rows[] = {17, 18, 14, 16}, zero[] = {1, 1, 2, 0}, dropped[] = {0, 1, 0, 0},
                   repeated[] = {0, 0, 0, 0}, not_after[] = {0, 0, 1, 0}, off[] = {0, 0, 0, 1};
        for (int u = 0; u < 4; ++u) {
          INFO("unit " << r.unit_names[u]);
          CHECK(r.report[u].rows == rows[u]);
          CHECK(r.report[u].zero_rows == zero[u]);
          CHECK(r.report[u].dropped == dropped[u]);
          CHECK(r.report[u].repeated == repeated[u]);
          CHECK(r.report[u].time_not_after == not_after[u]);
          CHECK(r.report[u].out_of_grid == off[u]);
        }
        const double id[] = {1, 2, 4, 7};
        for (int u = 0; u < 4; ++u)
          for (long e = 0; e < 9; ++e) {
            INFO("unit " << r.unit_names[u] << " epoch " << e);
            if (u == 1 && e == 2) {
              CHECK_FALSE(r.has(e, u));  // dot2's dropped sample 8
              CHECK(r.at(e, u)[0] == 0.0);
              continue;
            }
            REQUIRE(r.has(e, u));
            CHECK(r.at(e, u)[0] == static_cast<double>(e) + 6.25);  // the sample's k + 0.25
            CHECK(r.at(e, u)[1] == id[u]);
            CHECK(r.at(e, u)[2] == 100.0);  // of dot4's repeated rows (100, 200) the first is kept
          }
        CHECK_THAT(describe(r), Contains("dot2: 18 rows, 8 on the grid; not used: 1 start-up zero, 0 repeated, "
                                         "0 out of grid, 9 outside the common span; bad samples: 0 non-finite, 0 time not after the last; 1 epochs dropped"));
      }
    }
  }
}

SCENARIO("a wide CSV: every unit's columns in one file", "[recording]") {
  const RecordingFormat f = load_recording_format(kFormats + "/example_wide_csv.yaml");
  GIVEN("the example format, the file in rad/s with time in ms, a missing row, unit c starting up with zeros") {
    for (const std::string& path : {kData + "/wide/imus.csv", kData + "/wide"}) {
      WHEN("it is loaded as " + path) {
        const Recording r = load_recording(f, path);
        THEN("t0 is c's first sample, the missing row is a drop in every unit, rates are in deg/s") {
          CHECK(r.units == 3);
          CHECK(r.epochs == 7);  // 10 .. 70 ms
          for (int u = 0; u < 3; ++u) {
            CHECK_FALSE(r.has(2, u));  // 30 ms
            CHECK(r.report[u].dropped == 1);
            CHECK(r.report[u].zero_rows == (u == 2 ? 1 : 0));
          }
          CHECK(r.at(0, 0)[0] == Approx(units::rad_to_deg(0.1)));
          CHECK(r.at(4, 1)[2] == Approx(units::rad_to_deg(-0.05)));  // 50 ms
          CHECK(r.at(6, 2)[2] == Approx(units::rad_to_deg(0.21)));
          CHECK(r.report[0].file == kData + "/wide/imus.csv");
          CHECK_THAT(describe(r), Contains("a: 7 rows, 6 on the grid; not used: 0 start-up zero, 0 repeated, "
                                           "0 out of grid, 1 outside the common span; bad samples: 0 non-finite, 0 time not after the last; 1 epochs dropped"));
        }
      }
    }
  }
  GIVEN("a format with one file per unit") {
    THEN("a single file is refused") {
      CHECK_THAT(recording_error([] { load_recording(paths_format(), kData + "/wide/imus.csv"); }),
                 Contains("reads one file per unit: give the directory"));
    }
  }
}

SCENARIO("data errors name the file and line", "[recording]") {
  struct Case {
    const char* file;
    const char* message;
  };
  const Case cases[] = {
      {"bad_number.csv", "bad_number.csv:4: column 'wy': not a number '1.2.3'"},
      {"empty_value.csv", "empty_value.csv:3: column 'wy': empty value"},
      {"missing_column.csv", "missing_column.csv:1: no column 'wz' (unit u); the header has: t, wx, wy"},
      {"duplicate_column.csv", "duplicate_column.csv:1: column 'wx' (unit u) appears more than once"},
      {"gap.csv", "gap.csv:5: the time column spans 0.04 s over 4 rows, 0.03 s at 100 Hz"},
      {"short_row.csv", "short_row.csv:3: 3 fields, the header has 4"},
      {"long_row.csv", "long_row.csv:3: more fields than the header's 4 ('4' in field 5)"},
      {"header_only.csv", "header_only.csv:1: no data rows after the header"},
      {"empty_file.csv", "empty_file.csv: empty file"},
      {"all_zero.csv", "all_zero.csv: only start-up zero rows (2)"},
      {"truncated.csv.gz", "truncated.csv.gz: truncated gzip file"},
      {"no_such_file.csv", "no_such_file.csv: no such file or directory"},
  };
  for (const Case& c : cases) {
    GIVEN(std::string("errors/") + c.file) {
      THEN("loading fails with: " + std::string(c.message)) {
        const std::string msg = recording_error([&] { load_recording(one_unit(), kData + "/errors/" + c.file); });
        CHECK_THAT(msg, StartsWith(kData + "/errors/") && Contains(c.message));
      }
    }
  }
  GIVEN("a file with CRLF line ends, a blank line and numbers written '+4' and '5e-1'") {
    THEN("it loads") {
      const Recording r = load_recording(one_unit(), kData + "/errors/crlf_blank_lines.csv");
      REQUIRE(r.epochs == 2);
      CHECK(r.at(1, 0)[0] == 4.0);
      CHECK(r.at(1, 0)[1] == 0.5);
      CHECK(r.at(1, 0)[2] == -6.0);
    }
  }
  GIVEN("a header ending with a delimiter, rows with and without the empty trailing field") {
    THEN("it loads") {
      const Recording r = load_recording(one_unit(), kData + "/errors/header_comma.csv");
      CHECK(r.epochs == 2);
      CHECK(r.at(1, 0)[2] == 3.0);
    }
  }
}

SCENARIO("bad samples in a recording are counted and left out, as on the wire; the replay goes on", "[recording]") {
  const std::string dir = kData + "/bad_samples/";
  GIVEN("a row with a NaN rate, and one with -inf (row matching)") {
    for (const char* file : {"nan.csv", "inf.csv"}) {
      THEN(std::string(file) + " loads, that epoch absent and counted as non-finite") {
        const Recording r = load_recording(one_unit(), dir + file);
        REQUIRE(r.epochs == 2);
        CHECK(r.has(0, 0));
        CHECK_FALSE(r.has(1, 0));
        CHECK(r.report[0].non_finite == 1);
        CHECK(r.report[0].time_not_after == 0);
        CHECK(r.report[0].dropped == 1);
        for (double v : r.rate_deg_s) CHECK(std::isfinite(v));
        CHECK_THAT(describe(r), Contains("bad samples: 1 non-finite, 0 time not after the last; 1 epochs dropped"));
      }
    }
  }
  GIVEN("a time going backwards (row matching)") {
    THEN("that row is a bad sample: its epoch absent, the rows after it on the grid") {
      const Recording r = load_recording(one_unit(), dir + "backwards.csv");
      REQUIRE(r.epochs == 4);
      CHECK(r.has(2, 0));
      CHECK_FALSE(r.has(3, 0));
      CHECK(r.report[0].time_not_after == 1);
    }
  }
  GIVEN("a time going backwards under timestamp matching") {
    THEN("it is counted as a time not after the last, not taken as a repeat of an epoch") {
      const Recording r = load_recording(one_unit("timestamp"), dir + "backwards.csv");
      CHECK(r.epochs == 3);
      CHECK(r.report[0].repeated == 0);
      CHECK(r.report[0].time_not_after == 1);
      CHECK(r.report[0].dropped == 0);
    }
  }
  GIVEN("an Xsens-like session: a row with NaN and Infinity at a repeated time, then a time going back") {
    THEN("both rows are bad samples, every epoch of the grid is filled by the good rows") {
      const Recording r = load_recording(one_unit("timestamp"), dir + "xsens_like.csv");
      REQUIRE(r.epochs == 5);  // 0 .. 40 ms
      for (long k = 0; k < 5; ++k) CHECK(r.has(k, 0));
      CHECK(r.report[0].rows == 7);
      CHECK(r.report[0].non_finite == 1);
      CHECK(r.report[0].time_not_after == 1);
      CHECK(r.report[0].dropped == 0);
      for (double v : r.rate_deg_s) CHECK(std::isfinite(v));
    }
  }
}

SCENARIO("format errors are ConfigErrors naming file:line and key", "[recording]") {
  GIVEN("a valid format") {
    const RecordingFormat f = format_yaml(kGoodBody);
    THEN("its values are read") {
      CHECK(f.name == "g");
      CHECK(f.source == "f.yaml:2");
      CHECK(f.match == Match::timestamp);
      CHECK(f.time_to_s == 1e-3);
      CHECK(f.rate_to_deg_s == Approx(57.29577951));
      CHECK(f.skip_zero_rows);
      CHECK(f.delimiter == ',');
      REQUIRE(f.units.size() == 2);
      CHECK(f.units[1].rate[2] == "bz");
      CHECK(f.units[1].time == "t");
      CHECK(f.units[1].source == "f.yaml:10");
    }
  }
  struct Case {
    std::string from, to;  // a replacement in kGoodBody
    int line;
    const char* key;
    const char* message;
  };
  const Case cases[] = {
      {"  name: g\n", "  name: g\n  colour: red\n", 3, "colour", "unknown key"},
      {"match: timestamp", "match: rows", 4, "match", "expected row or timestamp, got 'rows'"},
      {"time_unit: ms", "time_unit: min", 6, "time_unit", "expected s, ms, us or ns"},
      {"rate_unit: rad_s", "rate_unit: deg_h", 7, "rate_unit", "expected deg_s or rad_s"},
      {"sample_rate_hz: 100", "sample_rate_hz: -1", 3, "sample_rate_hz", "must be > 0"},
      {"  time_column: t\n  time_unit: ms\n", "", 2, "time_column", "missing required key: match: timestamp"},
      {"  time_unit: ms\n", "", 2, "time_unit", "missing required key"},
      {"  time_column: t\n", "", 5, "time_unit", "time_unit without a time_column"},
      {"  units:\n", "  delimiter: ab\n  units:\n", 8, "delimiter", "expected one character"},
      {"  units:\n", "  skip_zero_rows: maybe\n  units:\n", 8, "skip_zero_rows", "expected true or false"},
      {"  units:\n    - {name: a, file: x.csv, columns: [ax, ay, az]}\n    - {name: b, file: x.csv, columns: [bx, by, bz]}\n",
       "  units: []\n", 8, "units", "at least one unit"},
      {"[bx, by, bz]", "[bx, by]", 10, "units[1].columns", "three column names, got 2"},
      {"[bx, by, bz]", "[bx, by, bx]", 10, "units[1].columns[2]", "column 'bx' is used for two axes"},
      {"[bx, by, bz]", "[bx, t, bz]", 10, "units[1].columns[1]", "column 't' is the time column"},
      {"[bx, by, bz]", "[bx, ' ', bz]", 10, "units[1].columns[1]", "a column name cannot be empty"},
      {"{name: b,", "{name: a,", 10, "units[1].name", "unit 'a' is named twice"},
      {"file: x.csv, columns: [bx", "file: sub/x.csv, columns: [bx", 10, "units[1].file", "without '/'"},
      {"columns: [bx", "colums: [bx", 10, "units[1].colums", "unknown key"},
  };
  for (const Case& c : cases) {
    std::string body = kGoodBody;
    const auto at = body.find(c.from);
    REQUIRE(at != std::string::npos);
    body.replace(at, c.from.size(), c.to);
    GIVEN("a format with '" + c.from + "' -> '" + c.to + "'") {
      THEN(std::string("it fails at line ") + std::to_string(c.line) + ", key " + c.key + ": " + c.message) {
        const config::ConfigError e = config_error([&] { format_yaml(body); });
        CHECK(e.file() == "f.yaml");
        CHECK(e.line() == c.line);
        CHECK_THAT(e.key(), Contains(c.key));
        CHECK_THAT(e.what(), Contains(c.message));
      }
    }
  }
  GIVEN("the project's format files") {
    THEN("fdi-montecarlo validate knows them") {
      for (const char* name : {"quadrotor_mimu_paths.yaml", "xsens_dot_raw.yaml", "example_wide_csv.yaml"})
        CHECK(config::validate_file(kFormats + "/" + name) == config::FileKind::recording_format);
    }
  }
  GIVEN("a format file whose top key is not recording_format") {
    THEN("loading it fails") {
      const std::string path = std::string(FDI_SOURCE_DIR) + "/configs/sensors/main_eg1300.yaml";
      CHECK_THROWS_AS(load_recording_format(path), config::ConfigError);
    }
  }
}

SCENARIO("recordings: lists expand globs against the config's directory, sorted naturally", "[recording]") {
  const RecordingFormat wide = load_recording_format(kFormats + "/example_wide_csv.yaml");
  auto list = [](const std::string& yaml, const std::string& dir) {
    return config::Document::parse(yaml, "list.yaml", dir).root().at("recordings");
  };
  GIVEN("a glob over run_1, run_2, run_10 and a default format") {
    const auto refs = recordings_from(list("recordings:\n  - sessions/run_*\n", kData), wide);
    THEN("they come in natural order, each loadable") {
      REQUIRE(refs.size() == 3);
      CHECK(refs[0].path == kData + "/sessions/run_1");
      CHECK(refs[1].path == kData + "/sessions/run_2");
      CHECK(refs[2].path == kData + "/sessions/run_10");
      CHECK(refs[2].source == "list.yaml:2");
      const Recording r = load_recording(refs[2].format, refs[2].path);
      CHECK(r.name == "run_10");
      CHECK(r.at(0, 0)[0] == Approx(units::rad_to_deg(10.0)));
    }
  }
  GIVEN("items {path, format} with the format as a file and inline, and a plain path") {
    const std::string yaml =
        "recordings:\n"
        "  - {path: mimu_path, format: " + kFormats + "/quadrotor_mimu_paths.yaml}\n"
        "  - path: wide/imus.csv\n"
        "    format:\n"
        "      name: inline\n"
        "      sample_rate_hz: 100\n"
        "      match: row\n"
        "      rate_unit: deg_s\n"
        "      units: [{name: a, file: imus.csv, columns: [a_wx, a_wy, a_wz]}]\n"
        "  - sessions/run_2\n";
    const auto refs = recordings_from(list(yaml, kData), wide);
    THEN("each gets its own format") {
      REQUIRE(refs.size() == 3);
      CHECK(refs[0].format.name == "quadrotor_mimu_paths");
      CHECK(refs[1].format.name == "inline");
      CHECK(refs[1].source == "list.yaml:3");
      CHECK(refs[2].format.name == "example_wide_csv");
      CHECK(load_recording(refs[1].format, refs[1].path).epochs == 7);
    }
  }
  GIVEN("a glob that matches nothing") {
    THEN("it fails naming the item's line") {
      const auto e = config_error([&] { recordings_from(list("recordings:\n  - sessions/run_1\n  - sessions/flight_*\n", kData), wide); });
      CHECK(e.line() == 3);
      CHECK_THAT(e.what(), Contains("no recording matches 'sessions/flight_*'"));
    }
  }
  GIVEN("a plain path that does not exist") {
    THEN("it fails naming the item's line") {
      const auto e = config_error([&] { recordings_from(list("recordings:\n  - sessions/run_3\n", kData), wide); });
      CHECK(e.line() == 2);
      CHECK_THAT(e.what(), Contains("recording 'sessions/run_3' not found"));
    }
  }
  GIVEN("a plain path and no default format") {
    THEN("it fails naming the item's line") {
      const auto e = config_error([&] { recordings_from(list("recordings:\n  - sessions/run_1\n", kData), std::nullopt); });
      CHECK(e.line() == 2);
      CHECK_THAT(e.what(), Contains("no format for 'sessions/run_1'"));
    }
  }
  GIVEN("an item with an unknown key") {
    THEN("it fails naming the key") {
      const auto e = config_error([&] { recordings_from(list("recordings:\n  - {path: wide, fmt: x}\n", kData), wide); });
      CHECK_THAT(e.key(), Contains("fmt"));
    }
  }
  GIVEN("the dataset's horizontal/path_* from its directory") {
    const auto refs = recordings_from(list("recordings:\n  - horizontal/path_*\n", kMimu), paths_format());
    THEN("all 27 paths, path_2 before path_10") {
      REQUIRE(refs.size() == 27);
      CHECK_THAT(refs[1].path, EndsWith("/path_2"));
      CHECK_THAT(refs[9].path, EndsWith("/path_10"));
      CHECK_THAT(refs[26].path, EndsWith("/path_27"));
    }
  }
}

SCENARIO("the real quadrotor-mimu data loads", "[recording]") {
  REQUIRE(std::filesystem::is_directory(kMimu + "/horizontal/path_1"));
  GIVEN("path_1 and path_27 with the paths format") {
    const RecordingFormat f = paths_format();
    WHEN("they are loaded") {
      const Recording r1 = load_recording(f, kMimu + "/horizontal/path_1");
      const Recording r27 = load_recording(f, kMimu + "/horizontal/path_27");
      THEN("4 units at 120 Hz, every row an epoch, nothing dropped") {
        CHECK(r1.units == 4);
        CHECK(r1.epochs == 2461);
        CHECK(r27.epochs == 3853);
        CHECK(r1.duration_s() == Approx(2461.0 / 120.0));
        for (const Recording* r : {&r1, &r27})
          for (int u = 0; u < 4; ++u) {
            CHECK(r->report[u].rows == r->epochs);
            CHECK(r->report[u].zero_rows == 0);
            CHECK(r->report[u].dropped == 0);
          }
        // IMU_1.csv's first row: Gyr_X,Gyr_Y,Gyr_Z = -43.30107498,0.29776594,-0.732632339
        CHECK(r1.at(0, 0)[0] == -43.30107498);
        CHECK(r1.at(0, 0)[1] == 0.29776594);
        CHECK(r1.at(0, 0)[2] == -0.732632339);
      }
    }
  }
  GIVEN("all 27 paths") {
    const auto refs = recordings_from(
        config::Document::parse("recordings:\n  - horizontal/path_*\n", "list.yaml", kMimu).root().at("recordings"),
        paths_format());
    THEN("each loads, well under a second") {
      for (const auto& ref : refs) {
        const auto t = std::chrono::steady_clock::now();
        const Recording r = load_recording(ref.format, ref.path);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        INFO(ref.path << ": " << s << " s");
        CHECK(r.units == 4);
        CHECK(r.epochs > 2000);
        CHECK(s < 1.0);
      }
    }
  }
  GIVEN("the raw session with the DOT format") {
    const RecordingFormat f = dot_format();
    WHEN("it is loaded") {
      const Recording r = load_recording(f, kMimu + "/raw");
      THEN("one start-up zero row per unit, no drop, repeat or off-grid row; 6782 common epochs") {
        CHECK(r.epochs == 6782);  // DOT1's first sample to DOT4's last
        CHECK(r.duration_s() == Approx(56.5).margin(0.05));
        const long rows[] = {6796, 6811, 6792, 6807};
        for (int u = 0; u < 4; ++u) {
          INFO("unit " << r.unit_names[u]);
          CHECK(r.report[u].rows == rows[u]);
          CHECK(r.report[u].zero_rows == 1);
          CHECK(r.report[u].dropped == 0);
          CHECK(r.report[u].repeated == 0);
          CHECK(r.report[u].out_of_grid == 0);
        }
        CHECK_THAT(describe(r), Contains("dot1: 6796 rows, 6782 on the grid; not used: 1 start-up zero, 0 repeated, "
                                         "0 out of grid, 13 outside the common span; bad samples: 0 non-finite, 0 time not after the last; 0 epochs dropped"));
      }
    }
    WHEN("it is loaded on a 120 Hz grid instead of the DOT's 8333 us") {
      RecordingFormat at120 = f;
      at120.sample_rate_hz = 120.0;
      const Recording r = load_recording(at120, kMimu + "/raw");
      THEN("the grid slips and the rows after ~52 s fall off it") {
        for (int u = 0; u < 4; ++u) {
          CHECK(r.report[u].out_of_grid > 400);
          CHECK(r.report[u].dropped == r.report[u].out_of_grid);
        }
      }
    }
  }
}

SCENARIO("a format gives each unit's accelerometer columns too: an accelerometer group reads those", "[recording][accel]") {
  GIVEN("the quadrotor paths format, whose units name Acc_X, Acc_Y, Acc_Z as their specific force") {
    const RecordingFormat f = paths_format();
    REQUIRE(f.has_specific_force());
    CHECK(f.units[2].specific_force == std::array<std::string, 3>{"Acc_X", "Acc_Y", "Acc_Z"});
    CHECK(f.units[2].rate == std::array<std::string, 3>{"Gyr_X", "Gyr_Y", "Gyr_Z"});
    WHEN("a path is loaded as specific force") {
      const Recording r = load_recording(f, kData + "/mimu_path", config::Quantity::specific_force);
      THEN("the values are the Acc columns in m/s^2, on the same grid as the rates") {
        CHECK(r.unit == "m_s2");
        CHECK(r.epochs == 6);
        for (int u = 0; u < 4; ++u)
          for (long k = 0; k < 6; ++k) {
            REQUIRE(r.has(k, u));
            CHECK(r.at(k, u)[0] == 0.1);
            CHECK(r.at(k, u)[1] == 0.2);
            CHECK(r.at(k, u)[2] == 9.8);
          }
      }
      AND_THEN("loaded as angular rate (the default) the same path gives the Gyr columns in deg/s") {
        const Recording g = load_recording(f, kData + "/mimu_path");
        CHECK(g.unit == "deg_s");
        CHECK(g.at(0, 0)[0] == 10.0);
      }
    }
  }
  GIVEN("the raw DOT session's format") {
    THEN("it has accelerometer columns for every unit as well") { CHECK(dot_format().has_specific_force()); }
  }
  GIVEN("a format whose specific force is in g") {
    const RecordingFormat f = format_yaml(
        "  name: g\n  sample_rate_hz: 120\n  match: row\n  rate_unit: deg_s\n  specific_force_unit: g\n  units:\n"
        "    - {name: imu1, file: IMU_1.csv*, columns: [Gyr_X, Gyr_Y, Gyr_Z], specific_force_columns: [Acc_X, Acc_Y, Acc_Z]}\n");
    THEN("the loader converts it with 1 g = 9.80665 m/s^2") {
      CHECK(f.specific_force_to_m_s2 == 9.80665);
      const Recording r = load_recording(f, kData + "/mimu_path", config::Quantity::specific_force);
      CHECK(r.at(0, 0)[2] == Approx(9.8 * 9.80665));
    }
  }
  GIVEN("a format without accelerometer columns") {
    const RecordingFormat f = load_recording_format(kFormats + "/example_wide_csv.yaml");
    REQUIRE_FALSE(f.has_specific_force());
    THEN("loading specific force from it fails, naming the unit and the missing key") {
      CHECK_THAT(recording_error([&] { load_recording(f, kData + "/wide/imus.csv", config::Quantity::specific_force); }),
                 Contains("unit 'a' of format 'example_wide_csv' has no specific_force_columns"));
    }
  }
  struct Case {
    std::string unit_line;
    const char* key;
    const char* message;
  };
  const Case cases[] = {
      {"    - {name: a, file: x.csv, columns: [ax, ay, az], specific_force_columns: [fx, fy]}\n", "specific_force_columns",
       "three column names, got 2"},
      {"    - {name: a, file: x.csv, columns: [ax, ay, az], specific_force_columns: [fx, ay, fz]}\n",
       "specific_force_columns[1]", "column 'ay' is one of the unit's rate columns"},
      {"    - {name: a, file: x.csv, columns: [ax, ay, az], specific_force_columns: [fx, t, fz]}\n",
       "specific_force_columns[1]", "column 't' is the time column"},
  };
  for (const Case& c : cases) {
    GIVEN("a unit " + c.unit_line) {
      THEN(std::string("the format fails at key ") + c.key + ": " + c.message) {
        const config::ConfigError e = config_error([&] {
          format_yaml("  name: g\n  sample_rate_hz: 100\n  match: row\n  time_column: t\n  time_unit: s\n"
                      "  rate_unit: deg_s\n  specific_force_unit: m_s2\n  units:\n" + c.unit_line);
        });
        CHECK_THAT(e.key(), Contains(c.key));
        CHECK_THAT(e.what(), Contains(c.message));
      }
    }
  }
  GIVEN("accelerometer columns without their unit, or an unknown unit") {
    THEN("the format fails at specific_force_unit") {
      const std::string unit = "    - {name: a, file: x.csv, columns: [ax, ay, az], specific_force_columns: [fx, fy, fz]}\n";
      const config::ConfigError missing =
          config_error([&] { format_yaml("  name: g\n  sample_rate_hz: 100\n  match: row\n  rate_unit: deg_s\n  units:\n" + unit); });
      CHECK_THAT(missing.key(), Contains("specific_force_unit"));
      CHECK_THAT(missing.what(), Contains("missing required key"));
      const config::ConfigError bad = config_error([&] {
        format_yaml("  name: g\n  sample_rate_hz: 100\n  match: row\n  rate_unit: deg_s\n  specific_force_unit: ft_s2\n  units:\n" + unit);
      });
      CHECK_THAT(bad.what(), Contains("expected m_s2 or g"));
    }
  }
}
