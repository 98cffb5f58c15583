// fdi-geometry: geometry report of a sensor group (GDOP, triad conditioning, coplanarity,
// isolability of each single-sensor fault), and a suggested 5th axis.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fdi/cli.hpp"
#include "fdi/config/group_config.hpp"
#include "fdi/model/error.hpp"
#include "fdi/model/geometry.hpp"
#include "fdi/runtime/isolation.hpp"
#include "fdi/runtime/parity.hpp"
#include "fdi/model/units.hpp"

using namespace fdi;

namespace {
const char* kHelp = R"(fdi-geometry - geometry report of a sensor group

Prints H, GDOP (mains), WGDOP (mains + helper, weights 1/sigma^2), the condition number of
every triad, any coplanarity problem, and, with 5 channels (4 mains + helper, or 5 mains),
the isolability of each single-sensor fault under the triad rule (eq. 3.6-3.7): for a unit
fault in sensor k, the largest spread between triads containing k (what phi is compared
with), and for a fault in a main, the spread between the four main-only triads (what the
helper's own eq. 3.6 test compares with eps: the helper-tie factor).

With at least 5 channels it also prints, for the noise-weighted parity strategy (parity_glr,
docs/parity.md), how far each main's fault lies from the closest other hypothesis in the
parity space whitened by the specs' noise: d^2 = |s_i|^2 (1 - cos^2(s_i, s_j)) per sample, so
that a step of size b is told from it after about margin / (d^2 b^2) samples.
)";

std::string label(int accused, int faulty, bool has_helper) {
  if (accused < 0) return "none";
  if (accused == faulty) return "CORRECT";
  if (has_helper && accused == 4) return "helper suspected";
  return "WRONG " + std::to_string(accused + 1);
}

void print_row(const char* label, const Eigen::RowVector3d& r) {
  std::printf("  %-10s [% .6f, % .6f, % .6f]\n", label, r(0), r(1), r(2));
}
}  // namespace

int main(int argc, char** argv) {
  std::string cfg;
  bool suggest = false;
  CLI::App app(kHelp, "fdi-geometry");
  fdi::cli::conventions(app);
  app.add_option("--config", cfg, "the group file")->type_name("GROUP.yaml")->required();
  app.add_flag("--suggest-axis", suggest,
               "propose the 5th axis that minimises the worst triad condition\n"
               "number, and the one that minimises the helper-noise gain of\n"
               "eq. 3.6 (what a noisy helper such as a MEMS cluster needs;\n"
               "see docs/isolation.md)");
  if (int rc = fdi::cli::parse(app, argc, argv); rc >= 0) return rc;
  return fdi::run_main<config::ConfigError, ModelError>("fdi-geometry", [&] {
    const GroupModel g = config::load_group(cfg);
    const MatrixX3 all = g.h_with_helper();
    const int n = static_cast<int>(all.rows());
    std::printf("group %s: %ld mains%s\n", g.name.c_str(), static_cast<long>(g.h.rows()),
                g.helper_count ? (", helper x" + std::to_string(g.helper_count) + " on one axis").c_str() : "");
    for (int i = 0; i < n; ++i) {
      const std::string label = i < g.h.rows() ? "sensor " + std::to_string(i + 1) : "helper (" + std::to_string(i + 1) + ")";
      print_row(label.c_str(), all.row(i));
    }
    std::printf("GDOP (mains) = %.4f   (minimum for n = %ld: %.4f)\n", gdop(g.h), static_cast<long>(g.h.rows()),
                3.0 / std::sqrt(static_cast<double>(g.h.rows())));
    if (g.helper_count) {
      Eigen::VectorXd w(n);
      for (int i = 0; i < g.h.rows(); ++i) w(i) = 1.0 / std::pow(g.sensors[static_cast<std::size_t>(i)].noise_sigma_deg_s, 2);
      w(n - 1) = static_cast<double>(g.helper_count) / std::pow(g.helper_spec.noise_sigma_deg_s, 2);
      std::printf("WGDOP (mains + helper, W = Cov^-1) = %.4g deg/s; mains alone %.4g deg/s\n", wgdop(all, w),
                  wgdop(g.h, w.head(g.h.rows())));
    }
    std::printf("triad condition numbers:\n");
    for (const auto& t : triads_of(n))
      std::printf("  {%d,%d,%d}  %8.3f\n", t[0] + 1, t[1] + 1, t[2] + 1, condition_number(triad_matrix(all, t)));
    const auto problems = geometry_problems(all);
    if (problems.empty()) std::printf("coplanarity: none\n");
    for (const auto& p : problems) std::printf("PROBLEM: %s\n", p.message.c_str());
    if (n == 5 && problems.empty()) {
      TriadIsolator iso(all, g.helper_count ? 4 : -1, {10, 1.0, 1.0});
      std::printf("isolability (unit fault in sensor k):\n  %-8s %22s %28s\n", "sensor", "spread with k (vs phi)",
                  "main-triad spread (vs eps)");
      for (int k = 0; k < 5; ++k) {
        double m[5] = {0, 0, 0, 0, 0};
        m[k] = 1.0;
        double without = 0, with = 0;
        iso.candidate_spreads(m, k, without, with);
        double main_spread = 0, dummy = 0;
        if (g.helper_count) iso.candidate_spreads(m, 4, main_spread, dummy);
        std::printf("  %-8d %22.4f %28s\n", k + 1, with,
                    g.helper_count && k < 4 ? std::to_string(main_spread).c_str() : "-");
      }
    }
    if (n >= 5 && problems.empty()) {
      std::vector<double> sigma;
      for (const auto& s : g.sensors) sigma.push_back(s.noise_sigma_deg_s);
      if (g.helper_count) sigma.push_back(g.helper_spec.noise_sigma_deg_s / std::sqrt(static_cast<double>(g.helper_count)));
      const ParitySpace ps(all, sigma);
      const Eigen::MatrixXd& s = ps.signatures();
      const char* unit = g.sensors.front().unit == "m_s2" ? "(m/s^2)^-2" : "(deg/s)^-2";
      std::printf("parity separation (whitened by the specs' noise, per sample, %s): closest other hypothesis\n", unit);
      for (int i = 0; i < g.h.rows(); ++i) {
        double best = 1e300;
        int closest = -1;
        for (int j = 0; j < n; ++j) {
          if (j == i) continue;
          const double c = s.col(i).dot(s.col(j)) / (s.col(i).norm() * s.col(j).norm());
          const double d2 = s.col(i).squaredNorm() * (1.0 - c * c);
          if (d2 < best) {
            best = d2;
            closest = j;
          }
        }
        std::printf("  fault in sensor %d: closest %s %d, d^2 = %.4g\n", i + 1, closest < g.h.rows() ? "sensor" : "helper",
                    closest + 1, best);
      }
    }
    // Noise-free sweep of each single-sensor fault under the group's own eps/phi: which sensor
    // the rule accuses as the fault grows. A healthy sensor accused alone is a wrong-isolation
    // window that a slowly growing (ramp) fault crosses.
    double eps = 0, phi = 0;
    std::string pairs = "one_contains_k";
    int tie_channel = 0;  // five_principal's helper_tie_channel (1-based, 0 = none)
    for (const auto& [k, v] : g.isolation.params) {
      if (k == "eps_deg_s") eps = std::atof(v.c_str());
      if (k == "phi_deg_s") phi = std::atof(v.c_str());
      if (k == "phi_pairs") pairs = v;
      if (k == "helper_tie_channel") tie_channel = std::atoi(v.c_str());
    }
    if (g.helper_count || tie_channel < 0 || tie_channel > 5) tie_channel = 0;  // the plugin refuses those
    if (n == 5 && problems.empty() && eps > 0 && phi > 0) {
      TriadRuleParams p{10, eps, phi, pairs == "both_contain_k" ? PhiPairs::both_contain_k : PhiPairs::one_contains_k,
                        tie_channel - 1};
      TriadIsolator iso(all, g.helper_count ? 4 : -1, p);
      std::printf("accusations as a single fault grows (eps %g, phi %g, noise-free%s):\n", eps, phi,
                  tie_channel ? (", a tie of sensor " + std::to_string(tie_channel) + " with one other goes to the other").c_str() : "");
      for (int k = 0; k < (g.helper_count ? 4 : 5); ++k) {
        std::printf("  fault in sensor %d:", k + 1);
        int last = -2;
        const double f_max = 20.0 * phi;
        for (double f = phi / 1000; f <= f_max; f *= 1.002) {
          double m[5] = {0, 0, 0, 0, 0};
          m[k] = f;
          const int acc = iso.sole_accused(iso.accusations(m));
          if (acc != last) {
            if (last != -2) std::printf(" %s until %.4g;", label(last, k, g.helper_count > 0).c_str(), f);
            last = acc;
          }
        }
        std::printf(" %s beyond\n", label(last, k, g.helper_count > 0).c_str());
      }
    }
    if (suggest) {
      if (g.h.rows() != 4) {
        std::printf("--suggest-axis: needs 4 mains\n");
      } else {
        double worst = 0;
        const Eigen::Vector3d a = suggest_helper_axis(g.h, &worst);
        const double el = units::rad_to_deg(std::asin(a(2)));
        const double az = units::rad_to_deg(std::atan2(a(1), a(0)));
        MatrixX3 h5(5, 3);
        h5.topRows(4) = g.h;
        h5.row(4) = a.transpose();
        std::printf("suggested 5th axis (conditioning): [%.6f, %.6f, %.6f] (azimuth %.3f deg, elevation %.3f deg), worst triad condition %.4f, helper-noise gain %.4f\n",
                    a(0), a(1), a(2), az, el, worst, helper_noise_gain(h5));
        double gain = 0;
        const Eigen::Vector3d b = suggest_helper_axis(g.h, &gain, AxisCriterion::helper_noise);
        h5.row(4) = b.transpose();
        std::printf("suggested 5th axis (helper noise): [%.6f, %.6f, %.6f] (azimuth %.3f deg, elevation %.3f deg), worst triad condition %.4f, helper-noise gain %.4f\n",
                    b(0), b(1), b(2), units::rad_to_deg(std::atan2(b(1), b(0))), units::rad_to_deg(std::asin(b(2))),
                    worst_triad_condition(h5), gain);
        if (g.helper_count)
          std::printf("current 5th axis: worst triad condition %.4f, helper-noise gain %.4f\n", worst_triad_condition(all),
                      helper_noise_gain(all));
      }
    }
    return 0;
  });
}
