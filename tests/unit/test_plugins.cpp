#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

#include "fdi/config/group_config.hpp"
#include "fdi/runtime/pipeline.hpp"
#include "fdi/plugin_host.hpp"
#include "fdi/simulation/montecarlo.hpp"
#include "fdi/plugin_sdk.h"
#include "fdi/simulation/sensor_model.hpp"

using namespace fdi;
using Catch::Matchers::Contains;

namespace {
const std::string kPluginDir = FDI_TEST_PLUGIN_DIR;
std::string fixture(const std::string& name) { return kPluginDir + "/" + plugin_file_name(name); }
GroupModel group(const std::string& name) {
  return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/" + name + ".yaml");
}
std::string plugin_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(no PluginError)";
}
}  // namespace

TEST_CASE("plugin loading failures name the plugin and the path", "[plugins]") {
  SECTION("file missing") {
    const auto msg = plugin_error([] { load_plugin_file(kPluginDir + "/nope.so", "nope"); });
    CHECK_THAT(msg, Contains("plugin 'nope'") && Contains("nope.so") && Contains("file not found"));
    const auto by_name = plugin_error([] { load_plugin("no_such_strategy"); });
    CHECK_THAT(by_name, Contains("fdi_strategy_no_such_strategy.so") && Contains("searched") && Contains("FDI_PLUGIN_PATH"));
  }
  SECTION("entry symbol missing") {
    const auto msg = plugin_error([] { load_plugin_file(fixture("fixture_no_entry")); });
    CHECK_THAT(msg, Contains("fixture_no_entry.so") && Contains("symbol 'fdi_plugin_entry' missing"));
  }
  SECTION("ABI mismatch") {
    const auto msg = plugin_error([] { load_plugin_file(fixture("fixture_bad_abi")); });
    CHECK_THAT(msg, Contains("fixture_bad_abi.so") && Contains("ABI mismatch") && Contains("ABI 102") && Contains("host speaks ABI " + std::to_string(FDI_PLUGIN_ABI_MAJOR) + "." + std::to_string(FDI_PLUGIN_ABI_MINOR)));
  }
  SECTION("a file holding another strategy") {
    const auto msg = plugin_error([] { load_plugin_file(fixture("fixture_wrong_name"), "fixture_wrong_name"); });
    CHECK_THAT(msg, Contains("holds strategy 'something_else'"));
  }
  SECTION("initialize fails with the plugin's message") {
    auto p = load_plugin_file(fixture("fixture_init_fails"), "fixture_init_fails");
    GroupModel g = group("four_main");
    g.isolation.plugin = "fixture_init_fails";
    g.isolation.source = "four_main.yaml:17";
    const auto msg = plugin_error([&] { PluginStrategy s(p, g); });
    CHECK_THAT(msg, Contains("plugin 'fixture_init_fails'") && Contains("initialize failed") &&
                        Contains("key 'threshold_deg_s'") && Contains("four_main.yaml:17"));
  }
  SECTION("the real strategies reject bad settings in initialize") {
    GroupModel g = group("aux_sensor");
    g.isolation.params.emplace_back("colour", "blue");
    CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }), Contains("key 'colour': unknown setting"));
    g = group("aux_sensor");
    for (auto& [k, v] : g.isolation.params)
      if (k == "eps_deg_s") v = "-1";
    CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }), Contains("key 'eps_deg_s'"));
    g = group("four_main");  // no helper
    g.isolation.plugin = "aux_sensor";
    g.isolation.params = {{"eps_deg_s", "0.002"}, {"phi_deg_s", "0.01"}};
    CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }), Contains("exactly one helper"));
    g = group("aux_sensor");  // the helper-tie channel is five_principal's setting only
    g.isolation.params.emplace_back("helper_tie_channel", "5");
    CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }), Contains("key 'helper_tie_channel': unknown setting"));
    for (const char* bad : {"6", "2.5", "five"}) {
      g = group("five_principal");
      g.isolation.params.emplace_back("helper_tie_channel", bad);
      CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }), Contains("key 'helper_tie_channel'"));
    }
    g = group("five_principal");
    g.isolation.params.emplace_back("helper_tie_channel", "0");
    CHECK_NOTHROW(make_strategy_factory(g));
    for (const char* name : {"aux_sensor", "knn_cluster", "five_principal"}) {
      g = group(name);
      REQUIRE(g.isolation.find("kappa_count"));  // the shipped files set it
      g.isolation.set("kappa_count", "sometimes");
      CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }),
                 Contains("key 'kappa_count'") && Contains("consecutive or reset_on_tie"));
      for (const char* ok : {"consecutive", "reset_on_tie"}) {
        g.isolation.set("kappa_count", ok);
        CHECK_NOTHROW(make_strategy_factory(g));
      }
      g.isolation.params.emplace_back("kappa_count", "consecutive");  // twice: refused, not first-wins
      CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }), Contains("key 'kappa_count': given twice"));
    }
  }
  SECTION("phi_pairs: refused unless one of its two words, and each word takes effect") {
    GroupModel g = group("five_principal");  // table 4.7: eps 1e-4, phi 5e-4
    g.isolation.set("phi_pairs", "all");
    CHECK_THAT(plugin_error([&] { make_strategy_factory(g); }),
               Contains("key 'phi_pairs': expected one_contains_k or both_contain_k, got 'all'"));
    // Noise-free, a 2.3e-4 step in sensor 1: its eq. 3.7 spread is 1.934 |f| = 4.45e-4 < phi
    // over the pairs with one triad containing it, 2.693 |f| = 6.19e-4 > phi over both-contain.
    const Eigen::Vector3d w(0.3, -0.2, 1.0);
    Eigen::VectorXd m = g.h * w;
    m(0) += 2.3e-4;
    const std::uint8_t act[5] = {1, 1, 1, 1, 1};
    IsolationEpoch e;
    e.main = m.data();
    e.active = act;
    e.detected = true;
    auto isolated_after_kappa = [&](const char* word) {
      g.isolation.set("phi_pairs", word);
      auto s = make_strategy_factory(g)();
      IsolationOutput out;
      std::string err;
      int isolated = -1;
      for (int k = 0; k < 10; ++k) {
        e.k = k;
        REQUIRE(s->evaluate(e, out, err));
        if (out.isolated >= 0) isolated = out.isolated;
      }
      return isolated;
    };
    CHECK(isolated_after_kappa("one_contains_k") == -1);
    CHECK(isolated_after_kappa("both_contain_k") == 0);
  }
  SECTION("a refused setting is pointed at by its own file and line") {
    const std::string yaml =
        "group:\n"                                        // 1
        "  name: bad line\n"                              // 2
        "  geometry: {preset: class_i_cone, n: 5}\n"      // 3
        "  sensors: {model: main_eg1300.yaml}\n"          // 4
        "  isolation:\n"                                  // 5
        "    plugin: five_principal\n"                    // 6
        "    eps_deg_s: 0.0001\n"                         // 7
        "    phi_deg_s: 0.0005\n"                         // 8
        "    kappa_count: sometimes\n";                   // 9
    const GroupModel bad = config::parse_group(yaml, "bad.yaml", std::string(FDI_SOURCE_DIR) + "/configs/sensors");
    CHECK(bad.isolation.source_of("kappa_count") == "bad.yaml:9");
    CHECK(bad.isolation.source_of("eps_deg_s") == "bad.yaml:7");
    const std::string msg = plugin_error([&] { make_strategy_factory(bad); });
    CHECK_THAT(msg, Contains("key 'kappa_count'") && Contains("(configured at bad.yaml:9)"));
    std::string setting = "(no PluginError)";
    try {
      make_strategy_factory(bad);
    } catch (const PluginError& e) {
      setting = e.setting();
    }
    CHECK(setting == "kappa_count");  // what `validate` points at
    GroupModel other = bad;  // a message that names no setting stays on the isolation block
    other.isolation.params = {{"eps_deg_s", "0.0001"}, {"phi_deg_s", "0.0005"}, {"colour", "blue"}};
    other.isolation.param_sources.clear();
    CHECK_THAT(plugin_error([&] { make_strategy_factory(other); }),
               Contains("key 'colour': unknown setting") && Contains("(configured at bad.yaml:6)"));
  }
}

TEST_CASE("a plugin built against an older minor of the ABI keeps loading and working", "[plugins]") {
  // GIVEN a plugin built with the frozen 4.0 header (its fdi_group_info lacks 4.1's fields)
  auto p = load_plugin_file(fixture("fixture_abi_4_0"), "fixture_abi_4_0");
  REQUIRE(p->descriptor().abi_major == FDI_PLUGIN_ABI_MAJOR);
  CHECK(p->descriptor().abi_minor == 0u);
  CHECK(FDI_PLUGIN_ABI_MINOR > 0u);
  // WHEN this host (4.1) initialises it and runs epochs through it
  GroupModel g = group("four_main");
  g.isolation.plugin = "fixture_abi_4_0";
  PluginStrategy s(p, g);
  double m[4] = {0, 0, 0, 0};
  std::uint8_t act[4] = {1, 1, 1, 1};
  IsolationEpoch e;
  e.main = m;
  e.active = act;
  IsolationOutput out;
  std::string err;
  // THEN every decision field it writes arrives (the fixture's fixed answer), nothing else
  for (long k = 0; k <= 3; ++k) {
    e.k = k;
    REQUIRE(s.evaluate(e, out, err));
  }
  CHECK(out.accused == 3);
  CHECK(out.isolated == 3);
  CHECK(out.confirmations == 3u);
  CHECK(out.fault.channel == 3);
  CHECK(out.fault.kind == FaultClass::step);
  CHECK(out.fault.onset_k == 1);
  CHECK(out.fault.magnitude == 0.5);
  CHECK(out.helper_good_mask == 0u);
  // AND a 4.0 plugin has no report(): the host says it makes no calibration report
  CalibrationReport rep;
  CHECK_FALSE(s.report(rep));
}

TEST_CASE("4.2: a strategy's calibration report and unit commits cross the ABI, checked", "[plugins]") {
  GroupModel g = group("four_main");
  g.isolation.plugin = "fixture_ok";
  PluginStrategy ok(load_plugin_file(fixture("fixture_ok"), "fixture_ok"), g);
  CalibrationReport rep;
  REQUIRE(ok.report(rep));
  CHECK(rep.state == CalibrationState::tracking);
  REQUIRE(rep.entries.size() == 2);
  CHECK(rep.entries[0].name == "time_offset_s");
  CHECK(rep.entries[0].unit == 1);
  CHECK(rep.entries[0].value == 0.0125);
  CHECK(rep.entries[1].channel == 2);
  CHECK(rep.entries[1].sigma == 0.05);
  // a unit commit whose mask does not hold the isolated channel is a strategy error
  g.isolation.plugin = "fixture_bad_mask";
  PluginStrategy bad(load_plugin_file(fixture("fixture_bad_mask"), "fixture_bad_mask"), g);
  double m[4] = {0, 0, 0, 0};
  std::uint8_t act[4] = {1, 1, 1, 1};
  IsolationEpoch e;
  e.main = m;
  e.active = act;
  IsolationOutput out;
  std::string err;
  for (long k = 0; k < 3; ++k) {
    e.k = k;
    REQUIRE(bad.evaluate(e, out, err));
  }
  e.k = 3;
  CHECK_FALSE(bad.evaluate(e, out, err));
  CHECK_THAT(err, Contains("isolated_mask"));
}

TEST_CASE("a descriptor shorter than the ABI's first layout is refused", "[plugins]") {
  CHECK(FDI_DESCRIPTOR_MIN_SIZE + sizeof(void*) == sizeof(fdi_plugin_descriptor));  // 4.2 appended report
  CHECK(FDI_DESCRIPTOR_MIN_SIZE > offsetof(fdi_plugin_descriptor, evaluate));
  // the right major, a descriptor that ends before evaluate: refused, not read past its end
  const auto msg = plugin_error([] { load_plugin_file(fixture("fixture_short_descriptor")); });
  CHECK_THAT(msg, Contains("fixture_short_descriptor.so") && Contains("ABI mismatch: descriptor of") &&
                      Contains("needs at least " + std::to_string(FDI_DESCRIPTOR_MIN_SIZE)));
}

TEST_CASE("plugins are found through FDI_PLUGIN_PATH and stay loaded while instances live", "[plugins]") {
  ::setenv("FDI_PLUGIN_PATH", ("/nonexistent:" + kPluginDir).c_str(), 1);
  // the environment's directories come first, in order, before the built-in ones
  const auto dirs = plugin_search_dirs();
  REQUIRE(dirs.size() >= 3);
  CHECK(dirs[0] == "/nonexistent");
  CHECK(dirs[1] == kPluginDir);
  GroupModel g = group("four_main");
  g.isolation.plugin = "fixture_ok";
  StrategyFactory make = make_strategy_factory(g);
  auto s = make();
  make = nullptr;  // drop every other reference to the library
  IsolationOutput out;
  std::string err;
  double m[4] = {0, 0, 0, 0};
  std::uint8_t act[4] = {1, 1, 1, 1};
  IsolationEpoch e;
  e.main = m;
  e.active = act;
  CHECK(s->evaluate(e, out, err));  // code still mapped: the instance keeps the library
  CHECK(s->name() == "fixture_ok");
  ::unsetenv("FDI_PLUGIN_PATH");
}

TEST_CASE("a strategy that throws is disabled and reported; detection and estimation go on", "[plugins]") {
  GroupModel g = group("four_main");
  g.isolation.plugin = "fixture_evaluate_throws";
  auto p = load_plugin_file(fixture("fixture_evaluate_throws"), "fixture_evaluate_throws");
  FdiPipeline pipe(g, std::make_unique<PluginStrategy>(p, g));
  SensorArray sensors(g.h, g.sensors, g.dt_s(), 3);
  FaultSpec f;
  f.channel = 1;
  f.onset_s = 1.0;
  f.magnitude_deg_s = 0.1;
  sensors.add_fault(f, 3);
  double raw[4];
  bool saw_disabled = false;
  for (long k = 0; k < 300; ++k) {
    sensors.sample(k, Eigen::Vector3d(0.5, 0, 0), raw);
    const auto& o = pipe.step(k, raw, nullptr);
    if (o.strategy_disabled) saw_disabled = true;
  }
  const auto& o = pipe.output();
  CHECK(saw_disabled);
  CHECK_THAT(o.strategy_error, Contains("fixture_evaluate_throws") && Contains("threw on purpose"));
  CHECK(o.detected);                // detection still latched
  CHECK(o.statistic_deg_s > 1e-3);  // still computed
  CHECK(o.isolated.empty());
  CHECK(o.estimate_deg_s.norm() > 0.4);  // estimation goes on (biased by the fault, as without FDI)
}

TEST_CASE("triad rule on hand-built epochs (eq. 3.6-3.7, kappa)", "[plugins][isolation]") {
  const GroupModel g = group("aux_sensor");
  const MatrixX3 h5 = g.h_with_helper();
  const Eigen::Vector3d w(0.3, -0.2, 1.0);
  auto epoch = [&](int faulty, double f) {
    Eigen::VectorXd m = h5 * w;
    if (faulty >= 0) m(faulty) += f;
    return m;
  };
  TriadIsolator iso(h5, 4, {10, 0.0025, 0.0125});
  SECTION("a large fault in main k: k alone is accused, isolated on the kappa-th epoch") {
    for (int k = 0; k < 4; ++k) {
      iso.reset();
      const Eigen::VectorXd m = epoch(k, 0.05);
      CHECK(iso.accusations(m.data()) == (1u << k));
      IsolationOutput out;
      for (int e = 1; e <= 10; ++e) {
        iso.step(m.data(), out);
        CHECK(out.accused == k);
        CHECK(out.confirmations == static_cast<unsigned>(e));
        CHECK(out.isolated == (e == 10 ? k : -1));
      }
    }
  }
  SECTION("a gap resets the count") {
    IsolationOutput out;
    const Eigen::VectorXd bad = epoch(2, 0.05);
    const Eigen::VectorXd good = epoch(-1, 0.0);
    for (int e = 0; e < 9; ++e) iso.step(bad.data(), out);
    iso.step(good.data(), out);
    CHECK(out.accused == -1);
    CHECK(out.confirmations == 0);
    for (int e = 0; e < 9; ++e) iso.step(bad.data(), out);
    CHECK(out.isolated == -1);
    iso.step(bad.data(), out);
    CHECK(out.isolated == 2);
  }
  SECTION("reset_on_tie (sec. 4.1.3.1): a gap keeps the count, another accused restarts it") {
    TriadRuleParams rp{10, 0.0025, 0.0125};
    rp.confirm_rule = ConfirmRule::reset_on_tie;
    TriadIsolator cum(h5, 4, rp);
    IsolationOutput out;
    const Eigen::VectorXd bad = epoch(2, 0.05);
    const Eigen::VectorXd good = epoch(-1, 0.0);
    for (int e = 0; e < 9; ++e) cum.step(bad.data(), out);
    for (int e = 0; e < 5; ++e) {
      cum.step(good.data(), out);
      CHECK(out.accused == -1);
      CHECK(out.confirmations == 9u);  // held, not reset
      CHECK(out.isolated == -1);       // nobody is isolated on an epoch without accusation
    }
    cum.step(bad.data(), out);
    CHECK(out.confirmations == 10u);
    CHECK(out.isolated == 2);  // the 10th accusation, not consecutive
    cum.reset();
    for (int e = 0; e < 9; ++e) cum.step(bad.data(), out);
    cum.step(epoch(1, 0.05).data(), out);  // another sole accused: its own count starts
    CHECK(out.accused == 1);
    CHECK(out.confirmations == 1u);
  }
  SECTION("consistent data accuse nobody") { CHECK(iso.accusations(epoch(-1, 0).data()) == 0u); }
  SECTION("a fault in the helper accuses the helper: reported, never committed") {
    const Eigen::VectorXd m = epoch(4, 0.5);
    CHECK(iso.sole_accused(iso.accusations(m.data())) == 4);
    IsolationOutput out;
    for (int e = 0; e < 30; ++e) {
      iso.step(m.data(), out);
      CHECK(out.isolated == -1);
      CHECK(out.helper_fault == (e + 1 >= 10));
    }
  }
  SECTION("helper tie: main k and the helper accused together count as main k") {
    // eps above 1.22 |f|: the helper's own eq. 3.6 test passes on the main triads too
    // (a fault of 0.01 in sensor 1 with eps = 0.013 = 1.3 |f|, phi = 0.01)
    TriadIsolator wide(h5, 4, {10, 0.013, 0.01});
    const Eigen::VectorXd m = epoch(0, 0.01);
    const unsigned mask = wide.accusations(m.data());
    CHECK(mask == ((1u << 0) | (1u << 4)));
    CHECK(wide.sole_accused(mask) == 0);
    double without = 0, with = 0;
    wide.candidate_spreads(m.data(), 4, without, with);
    CHECK(without == Approx(1.2247 * 0.01).epsilon(1e-3));  // the helper's eq. 3.6 spread: 1.22 |f|
    CHECK(wide.sole_accused((1u << 1) | (1u << 2)) == -1);  // two mains: no decision
  }
}

TEST_CASE("five mains: the helper-tie rule for sensor 5 (the thesis's 5-main runs)", "[plugins][isolation]") {
  const GroupModel g = group("five_principal");
  const MatrixX3& h5 = g.h;
  REQUIRE(h5.rows() == 5);
  const Eigen::Vector3d w(0.3, -0.2, 1.0);
  auto epoch = [&](double f) {
    Eigen::VectorXd m = h5 * w;
    m(0) += f;  // a step in sensor 1
    return m;
  };
  // Table 4.6's settings. Noise-free, a 2e-4 step in sensor 1 accuses its two neighbours on
  // the cone, sensors 2 and 5 (their eq. 3.6 spread 1.665 |f| < eps, eq. 3.7 2.693 |f| > phi),
  // and not sensor 1 (1.934 |f| < phi); 3e-4 accuses 1, 2 and 5 (1.665 x 3e-4 = 4.994e-4 < eps).
  const TriadRuleParams text{10, 5e-4, 5e-4};
  TriadRuleParams thesis = text;
  thesis.tie_channel = 4;
  TriadIsolator literal(h5, -1, text), tie5(h5, -1, thesis);
  const unsigned m2 = literal.accusations(epoch(2e-4).data());
  const unsigned m3 = literal.accusations(epoch(3e-4).data());
  CHECK(m2 == ((1u << 1) | (1u << 4)));
  CHECK(m3 == ((1u << 0) | (1u << 1) | (1u << 4)));
  CHECK(tie5.accusations(epoch(2e-4).data()) == m2);  // the rule changes the decision, not the tests
  SECTION("the text's rule: every tie is no decision") {
    CHECK(literal.sole_accused(m2) == -1);
    CHECK(literal.sole_accused(m3) == -1);
  }
  SECTION("sensor 5 with exactly one other: the other (a wrong isolation of sensor 2 at 2e-4)") {
    CHECK(tie5.sole_accused(m2) == 1);
    CHECK(tie5.sole_accused(m3) == -1);  // two others with sensor 5: still no decision
    CHECK(tie5.sole_accused((1u << 0) | (1u << 4)) == 0);
    CHECK(tie5.sole_accused(1u << 4) == 4);  // sensor 5 alone is an ordinary main here
    IsolationOutput out;
    const Eigen::VectorXd m = epoch(2e-4);
    for (int e = 1; e <= 10; ++e) tie5.step(m.data(), out);
    CHECK(out.isolated == 1);
    CHECK_FALSE(out.helper_fault);
  }
  SECTION("reset_on_tie: a tie restarts the count") {
    TriadRuleParams rp = text;
    rp.confirm_rule = ConfirmRule::reset_on_tie;
    TriadIsolator cum(h5, -1, rp);
    const Eigen::VectorXd big = epoch(0.05);  // sensor 1 alone
    REQUIRE(cum.accusations(big.data()) == 1u);
    IsolationOutput out;
    for (int e = 0; e < 9; ++e) cum.step(big.data(), out);
    CHECK(out.confirmations == 9u);
    cum.step(epoch(3e-4).data(), out);  // 1, 2 and 5 accused
    CHECK(out.accused == -1);
    CHECK(out.confirmations == 0u);
    for (int e = 0; e < 9; ++e) cum.step(big.data(), out);
    CHECK(out.isolated == -1);
    cum.step(big.data(), out);
    CHECK(out.isolated == 0);
  }
  SECTION("configuration") {
    CHECK_THROWS_WITH(TriadIsolator(h5, -1, TriadRuleParams{10, 5e-4, 5e-4, PhiPairs::one_contains_k, 5}),
                      Contains("tie channel out of range"));
    const GroupModel aux = group("aux_sensor");
    CHECK_THROWS_WITH(TriadIsolator(aux.h_with_helper(), 4, TriadRuleParams{10, 5e-4, 5e-4, PhiPairs::one_contains_k, 2}),
                      Contains("applies to the helper only"));
  }
}

TEST_CASE("kNN validation of a cluster (sec. 2.5)", "[plugins][isolation]") {
  const double x[] = {1.00, 1.02, 0.98, 1.01, 0.99, 1.03, 0.97, 5.0};
  const KnnResult r = knn_validate(x, 8, 6, 0.1);
  CHECK(r.good_count == 7);
  CHECK((r.good_mask & (1u << 7)) == 0);  // the outlier is not validated
  CHECK(r.value == Approx(1.0));           // mean of the good members
  const double spread[] = {0.0, 1.0, 2.0, 3.0, 10.0};
  const KnnResult none = knn_validate(spread, 5, 2, 0.5);
  CHECK(none.good_count == 0);
  CHECK(none.value == Approx(2.0));  // median when no member is good
}

// GIVEN each strategy's own config file, WHEN a 0.1 deg/s step hits each main sensor in turn,
// THEN that sensor is isolated and the recovered estimate is back within 3 sigma of the truth.
TEST_CASE("every strategy isolates a 0.1 deg/s step in each main and recovers", "[plugins][isolation][slow]") {
  const std::string name = GENERATE(std::string("aux_sensor"), std::string("knn_cluster"), std::string("five_principal"));
  const GroupModel g = group(name);
  const StrategyFactory make = make_strategy_factory(g);
  Trajectory truth;
  truth.kind = Trajectory::Kind::thesis_eq_4_1;
  for (int ch = 0; ch < g.h.rows(); ++ch) {
    INFO(name << ", fault in sensor " << ch + 1);
    const std::uint64_t seed = 100 + static_cast<std::uint64_t>(ch);
    SensorArray mains(g.h, g.sensors, g.dt_s(), seed);
    FaultSpec f;
    f.channel = ch;
    f.onset_s = 5.0;
    f.magnitude_deg_s = 0.1;
    mains.add_fault(f, seed);
    SensorArray helpers = make_helper_array(g, g.dt_s(), seed + 77);
    FdiPipeline pipe(g, make());
    std::vector<double> raw(static_cast<std::size_t>(g.h.rows())), hraw(static_cast<std::size_t>(g.helper_count));
    long isolated_at = -1;
    for (long k = 0; k < 1500; ++k) {
      const Eigen::Vector3d w = truth.at(static_cast<double>(k) * g.dt_s());
      mains.sample(k, w, raw.data());
      helpers.sample(k, w, hraw.data());
      const auto& o = pipe.step(k, raw.data(), hraw.data());
      if (o.isolated_now >= 0 && isolated_at < 0) isolated_at = k;
    }
    const auto& o = pipe.output();
    REQUIRE(o.isolated.size() == 1);
    CHECK(o.isolated[0] == ch);
    CHECK(isolated_at > 500);              // not before the onset
    CHECK(isolated_at < 500 + 200);        // within 2 s
    CHECK_FALSE(o.strategy_disabled);
    // 3 sigma of the least-squares estimate on the remaining mains: turn-on bias + filtered noise
    MatrixX3 rest(g.h.rows() - 1, 3);
    for (int i = 0, r = 0; i < g.h.rows(); ++i)
      if (i != ch) rest.row(r++) = g.h.row(i);
    const auto pinv = pseudo_inverse(rest);
    const double s_b0 = g.sensors[0].bias_initial_sigma_deg_s;
    const double s_nu = g.sensors[0].noise_sigma_deg_s * std::sqrt(19.0) / 9.0;  // after (1 2 3 2 1)/9
    const Eigen::Vector3d sigma = ((pinv * pinv.transpose()).diagonal() * (s_b0 * s_b0 + s_nu * s_nu)).cwiseSqrt();
    const Eigen::Vector3d err = o.estimate_deg_s - truth.at(static_cast<double>(o.filtered_k) * g.dt_s());
    for (int a = 0; a < 3; ++a) CHECK(std::abs(err(a)) < 3.0 * sigma(a));
    CHECK(o.gdop == Approx(gdop(rest)));
    CHECK(o.can_detect == (g.h.rows() - 1 >= 4));  // 5 mains leave 4: detection goes on
  }
}

namespace {
/// The simulator's streams for scenario seed 10 (group 0 of fdi-sim): the assembly whose aux
/// turn-on bias is 2.2 sigma, with a 0.1 deg/s step in sensor 4 at onset_s, on the thesis's
/// trajectory, run through group g's pipeline for up to `epochs`.
struct Seed10Run {
  int isolated = -1;
  long isolated_k = -1;
  bool detected = false;
  double aux_bias = 0.0;
};
Seed10Run run_seed10_sensor4_step(const GroupModel& g, double onset_s, long epochs) {
  const std::uint64_t gs = derive_seed(10, 0, 0x51);  // fdi-sim: group 0 of a scenario with seed 10
  SensorArray mains(g.h, g.sensors, g.dt_s(), derive_seed(gs, 1));
  FaultSpec f;
  f.channel = 3;
  f.onset_s = onset_s;
  f.magnitude_deg_s = 0.1;
  mains.add_fault(f, derive_seed(gs, 4, 0));
  SensorArray aux = make_helper_array(g, g.dt_s(), derive_seed(gs, 2));
  Seed10Run r;
  r.aux_bias = aux.bias_deg_s()(0);
  FdiPipeline pipe(g, make_strategy_factory(g)());
  Trajectory tr;
  tr.kind = Trajectory::Kind::thesis_eq_4_1;
  double m[4], a[1];
  for (long k = 0; k < epochs && r.isolated < 0; ++k) {
    const Eigen::Vector3d w = tr.at(static_cast<double>(k) * g.dt_s());
    mains.sample(k, w, m);
    aux.sample(k, w, a);
    r.isolated = pipe.step(k, m, a).isolated_now;
    if (r.isolated >= 0) r.isolated_k = k;
  }
  r.detected = pipe.output().detected || r.isolated >= 0;
  return r;
}
}  // namespace

// A limit of the thesis's aux rule (docs/service.md), on the simulator's streams for scenario
// seed 10: GIVEN an assembly whose aux turn-on bias is 2.2 sigma, WHEN sensor 4 steps by
// 0.1 deg/s, THEN the fault is detected but never isolated (eq. 3.6 cannot hold for sensor 4);
// with the aux bias zeroed, the same streams isolate sensor 4.
TEST_CASE("a large aux turn-on bias makes the thesis rule unable to isolate sensor 4", "[plugins][isolation]") {
  GroupModel g = group("aux_sensor");
  const Seed10Run biased = run_seed10_sensor4_step(g, 1.5, 400);
  CHECK(biased.isolated == -1);
  CHECK(biased.detected);
  CHECK(biased.aux_bias == Approx(6.05e-4).epsilon(0.01));  // 2.2 x the EG-120's 2.78e-4 deg/s
  g.helper_spec.bias_initial_sigma_deg_s = 0.0;
  const Seed10Run zeroed = run_seed10_sensor4_step(g, 1.5, 400);
  CHECK(zeroed.isolated == 3);
  CHECK(zeroed.aux_bias == 0.0);
}

// The same streams (the step at 6 s, after the 5 s calibration): parity_glr estimates the aux
// bias against the mains and subtracts it, so it isolates sensor 4 where the thesis rule cannot.
TEST_CASE("parity_glr isolates sensor 4 despite the aux turn-on bias that defeats the thesis rule", "[plugins][isolation][bias]") {
  const Seed10Run r = run_seed10_sensor4_step(group("parity_glr"), 6.0, 1000);
  CHECK(r.aux_bias == Approx(6.05e-4).epsilon(0.01));
  CHECK(r.isolated == 3);
  CHECK(r.isolated_k > 600);
  CHECK(r.isolated_k < 630);  // within 0.3 s of the onset
}
