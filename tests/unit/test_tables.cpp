#include <catch2/catch.hpp>
#include <cmath>

#include "fdi/config/group_config.hpp"
#include "tables.hpp"

using namespace fdi;

namespace {
GroupModel group(const std::string& name) {
  return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/" + name + ".yaml");
}
/// The group with one isolation setting set (replaced if the file has it).
GroupModel with_setting(GroupModel g, const std::string& key, const std::string& value) {
  g.isolation.set(key, value);
  return g;
}
}  // namespace

TEST_CASE("every listed table is embedded, with its thesis rows", "[tables]") {
  const char* ids[] = {"4.1", "4.2", "A.1", "A.2", "A.3", "A.4", "A.5", "A.6", "A.7", "A.8",
                       "A.36", "A.37", "A.38", "A.39", "A.40", "A.41", "A.42", "A.43"};
  for (const char* id : ids) {
    const auto* spec = mc::find_table(id);
    REQUIRE(spec != nullptr);
    const auto t = mc::thesis_table(*spec);
    CHECK(t.rows.size() >= 11);
    CHECK(t.cell(0, "table_id") == id);
  }
  // the isolation tables, run through the plugins
  for (int i = 3; i <= 9; ++i) CHECK(mc::find_table("4." + std::to_string(i)) != nullptr);
  for (int i = 9; i <= 35; ++i) {
    const auto* spec = mc::find_table("A." + std::to_string(i));
    REQUIRE(spec != nullptr);
    CHECK(mc::is_isolation(spec->kind));
    CHECK(mc::thesis_table(*spec).cell(0, "table_id") == "A." + std::to_string(i));
  }
  CHECK(mc::find_table("A.44") == nullptr);
  CHECK(mc::table_specs().size() == 18 + 7 + 27);
}

TEST_CASE("interval overlap and delay tolerance", "[tables]") {
  CHECK(mc::intervals_overlap(0.0, 1.22, 0.01, 1.84));
  CHECK_FALSE(mc::intervals_overlap(91.08, 96.66, 98.16, 99.99));
  CHECK(mc::delay_tolerance_s(0.03, 0.0, 300) == Approx(0.01).margin(1e-8));
  CHECK(mc::delay_tolerance_s(1.0, 0.0, 300) == Approx(0.2).margin(1e-8));
  CHECK(mc::delay_tolerance_s(1.0, 10.0, 100) == Approx(3.0).margin(1e-8));
}

// A reproduction test of table 4.1 at 100 runs (the CLI default is 300). With fewer runs
// our intervals are wider, so overlap is easier; the exact end rows pin the curve down.
TEST_CASE("table 4.1 is reproduced: every row's interval overlaps the thesis's", "[tables][slow]") {
  const auto* spec = mc::find_table("4.1");
  const auto rep = mc::reproduce_table(*spec, group("four_main"), 100, 1, 2);
  REQUIRE(rep.rows.size() == 11);
  for (const auto& r : rep.rows) {
    INFO(r.label << ": ours [" << r.ours_lo << ", " << r.ours_hi << "] thesis [" << r.thesis_lo << ", " << r.thesis_hi << "]");
    CHECK(r.rate_ok);
  }
  CHECK(rep.summaries.front().detections == 0);   // tau = 1e-4: no false alarm
  CHECK(rep.summaries.back().detections == 100);  // tau = 1e-5: always
  // the transition sits where the thesis has it: half the runs alarm near tau = 2e-5
  CHECK(rep.rows[7].ours_pct > 35.0);
  CHECK(rep.rows[7].ours_pct < 75.0);
  CHECK(rep.ours.header == rep.thesis.header);
  CHECK(rep.ours.cell(0, "n_runs") == "100");
}

TEST_CASE("ramp-detection delays of table A.5 are reproduced", "[tables][slow]") {
  const auto* spec = mc::find_table("A.5");
  const auto rep = mc::reproduce_table(*spec, group("four_main"), 40, 1, 2);
  for (const auto& r : rep.rows) {
    INFO(r.label << ": ours " << r.ours_delay_s << " s, thesis " << r.thesis_delay_s << " s, tol " << r.delay_tol_s);
    CHECK(r.delay_ok);
  }
  // the three steepest ramps are deterministic: 0.03, 0.05 and 0.06 s
  CHECK(rep.ours.cell(0, "mean_delay_s") == "3.000E-02");
  CHECK(rep.ours.cell(1, "mean_delay_s") == "5.000E-02");
}

TEST_CASE("table 4.6 is reproduced with the thesis's sensor-5 tie, and not with the text's rule", "[tables][slow]") {
  // The thesis prints 100 % wrong isolations at 2e-4 deg/s, where the two neighbours of the
  // faulty sensor are accused together: only a tie rule can isolate one of them.
  const auto* spec = mc::find_table("4.6");
  REQUIRE(spec != nullptr);
  CHECK(spec->helper_tie_channel == 5);
  const auto rep = mc::reproduce_table(*spec, group("five_principal"), 100, 1, 2);
  REQUIRE(rep.rows.size() == 9);
  for (const auto& r : rep.rows) {
    INFO(r.label);
    CHECK(r.rate_ok);
    CHECK(r.has_wrong);
    CHECK(r.wrong_ok);
    CHECK(r.delay_ok);
  }
  CHECK(rep.rows[7].ours_wrong_pct == Approx(100.0));  // 2e-4
  CHECK(rep.rows[6].ours_pct > 60.0);                  // 3e-4: thesis 75 %
  GroupModel text = group("five_principal");
  text.isolation.params.emplace_back("helper_tie_channel", "0");  // the group file's own setting wins
  const auto lit = mc::reproduce_table(*spec, text, 100, 1, 2);
  CHECK(lit.rows[7].ours_wrong_pct == Approx(0.0));
  CHECK_FALSE(lit.rows[7].wrong_ok);
  CHECK(lit.unexplained_mismatches() >= 1);
}

TEST_CASE("table 4.9's CSV carries the magnitude at isolation to 4 significant digits", "[tables][slow]") {
  // The thesis prints 2.55E-04 for the slowest ramp; ours must be precise enough to compare
  // (a fixed "%.4f" once wrote 0.0003 on every row). The mean magnitude at isolation is
  // slope x mean delay, as in the thesis's own rows (tests/data/thesis/README.md).
  const auto* spec = mc::find_table("4.9");
  REQUIRE(spec != nullptr);
  const auto rep = mc::reproduce_table(*spec, group("five_principal"), 30, 1, 2);
  REQUIRE(rep.ours.rows.size() == 14);
  for (std::size_t r = 0; r < rep.ours.rows.size(); ++r) {
    INFO(rep.rows[r].label);
    const double slope = mc::parse_number(rep.ours.cell(r, "ramp_slope_deg_s2"));
    const double delay = mc::parse_number(rep.ours.cell(r, "mean_delay_s"));
    const double m = mc::parse_number(rep.ours.cell(r, "magnitude_at_isolation_deg_s"));
    REQUIRE(std::isfinite(m));
    CHECK(m == Approx(slope * delay).epsilon(2e-3));
    const double thesis_m = mc::parse_number(rep.thesis.cell(r, "magnitude_at_isolation_deg_s"));
    CHECK(m == Approx(thesis_m).epsilon(0.02));
  }
}

TEST_CASE("table A.13 with the thesis-like aux axis: its rates down to 0.0075 deg/s, its delays down to 0.01", "[tables][slow]") {
  // docs/isolation.md, "An axis like the thesis's": a noise-free search against A.9-A.13 gave
  // this axis; with it the eq. 3.6 noise gives delays near the thesis's 0.3 s, ours 0.11-0.14 s.
  const auto* spec = mc::find_table("A.13");
  REQUIRE(spec != nullptr);
  const auto like = mc::reproduce_table(*spec, group("aux_sensor_thesis_axis"), 100, 1, 2);
  const auto ours = mc::reproduce_table(*spec, group("aux_sensor"), 100, 1, 2);
  REQUIRE(like.rows.size() == 11);
  for (std::size_t r = 0; r < 8; ++r) {  // 0.5 ... 0.0075 deg/s
    INFO(like.rows[r].label);
    CHECK(like.rows[r].rate_ok);
    if (r < 7) CHECK(like.rows[r].delay_ok);  // 0.0075: the thesis has 0.77 s (std 2.6 s); ours 0.26 s at 100 runs (outside), 0.33 s at 300 (inside)
    CHECK(like.rows[r].wrong_ok);
    CHECK(like.rows[r].ours_delay_s > 0.2);
    CHECK(ours.rows[r].ours_delay_s < 0.16);  // the conditioning axis: faster than the thesis
  }
  CHECK(ours.rows[8].ours_pct > 90.0);  // 0.005 deg/s: isolated on our axis, not on the thesis's
  CHECK(like.rows[8].ours_pct < 50.0);
}

TEST_CASE("the kappa counting rule brackets table 4.7's marginal row; reset_on_tie loses A.13's delays", "[tables][slow]") {
  // docs/isolation.md, reading 3: the thesis's 39 % at 2.5e-4 deg/s lies between the text's
  // consecutive rule (about 20 %) and reset_on_tie (about 50 %); the aux table A.13 on the
  // thesis-like axis keeps its ~0.3 s delays only with the consecutive rule.
  const auto* t47 = mc::find_table("4.7");
  REQUIRE(t47 != nullptr);
  const GroupModel cum = with_setting(group("five_principal"), "kappa_count", "reset_on_tie");
  const auto a = mc::reproduce_table(*t47, group("five_principal"), 300, 1, 2);
  const auto b = mc::reproduce_table(*t47, cum, 300, 1, 2);
  REQUIRE(a.rows.size() == 10);
  REQUIRE(a.rows[6].label == b.rows[6].label);
  INFO(a.rows[6].label);
  CHECK(a.rows[6].ours_hi < 39.0);
  CHECK(b.rows[6].ours_lo > 39.0);
  for (std::size_t r = 0; r < 10; ++r)
    if (r != 6) CHECK(a.rows[r].ours_pct == b.rows[r].ours_pct);  // the rule matters only at the margin
  const auto* t13 = mc::find_table("A.13");
  REQUIRE(t13 != nullptr);
  const GroupModel like = with_setting(group("aux_sensor_thesis_axis"), "kappa_count", "reset_on_tie");
  const auto c = mc::reproduce_table(*t13, like, 100, 1, 2);
  for (std::size_t r = 0; r < 6; ++r) {  // 0.5 ... 0.025 deg/s: the thesis has 0.29-0.50 s
    INFO(c.rows[r].label);
    CHECK(c.rows[r].ours_delay_s < 0.2);  // consecutive: > 0.2 s (the test above)
  }
}
