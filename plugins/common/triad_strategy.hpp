#pragma once
// The triad rule (eq. 3.5-3.7 + kappa) as a plugin class, shared by aux_sensor, knn_cluster
// and five_principal; they differ in where the 5th measurement comes from.
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "fdi/runtime/isolation.hpp"
#include "fdi/plugin_params.hpp"
#include "fdi/plugin_sdk.h"

namespace fdi_plugins {

enum class Fifth { aux_sensor, knn_cluster, five_principal };

template <Fifth kind>
class TriadStrategy {
 public:
  fdi_sdk::Error initialize(const fdi_group_info& g) {
    const fdi_sdk::Params p(g);
    // Thresholds are in the group's unit: *_deg_s for gyros, *_m_s2 for accelerometers.
    std::set<std::string> allowed = {"kappa", "eps_deg_s", "phi_deg_s", "eps_m_s2", "phi_m_s2", "phi_pairs", "kappa_count"};
    if (kind == Fifth::five_principal) allowed.insert("helper_tie_channel");
    if (kind == Fifth::knn_cluster) allowed.insert({"k_neighbors", "rho_deg_s", "rho_m_s2"});
    if (auto e = p.unknown_keys(allowed); e.failed()) return e;
    auto unit_key = [&](const std::string& base, fdi_sdk::Error& err) {
      const bool a = p.find(base + "_m_s2") != nullptr;
      if (a && p.find(base + "_deg_s")) err = fdi_sdk::setting_error(base + "_m_s2", "give " + base + "_deg_s or " + base + "_m_s2, not both");
      return base + (a ? "_m_s2" : "_deg_s");
    };
    fdi_sdk::Error uerr;
    const std::string eps_key = unit_key("eps", uerr), phi_key = unit_key("phi", uerr), rho_key = unit_key("rho", uerr);
    if (uerr.failed()) return uerr;
    double kappa = 10, eps = 0, phi = 0;
    if (auto e = p.number("kappa", kappa, 1, 100000, false); e.failed()) return e;
    if (auto e = p.number(eps_key, eps, 1e-12, 1e6); e.failed()) return e;
    if (auto e = p.number(phi_key, phi, 1e-12, 1e6); e.failed()) return e;
    if (kind == Fifth::knn_cluster) {
      double k = 6, rho = 0;
      if (auto e = p.number("k_neighbors", k, 1, 62); e.failed()) return e;
      if (auto e = p.number(rho_key, rho, 1e-12, 1e6); e.failed()) return e;
      k_neighbors_ = static_cast<int>(k);
      rho_ = rho;
    }
    int pairs = 0, rule = 0;  // the first word is the default
    if (auto e = p.choice("phi_pairs", {"one_contains_k", "both_contain_k"}, pairs); e.failed()) return e;
    if (auto e = p.choice("kappa_count", {"consecutive", "reset_on_tie"}, rule); e.failed()) return e;
    const auto phi_pairs = pairs ? fdi::PhiPairs::both_contain_k : fdi::PhiPairs::one_contains_k;
    const auto confirm_rule = rule ? fdi::ConfirmRule::reset_on_tie : fdi::ConfirmRule::consecutive;
    // five_principal: the helper-tie rule for one of the 5 mains (1-based; 0, the default:
    // none), as the thesis's 5-main tables show it applied to sensor 5 (docs/isolation.md).
    double tie_channel = 0;
    if (auto e = p.number("helper_tie_channel", tie_channel, 0, 5, false); e.failed()) return e;
    if (tie_channel != std::floor(tie_channel))
      return fdi_sdk::setting_error("helper_tie_channel", "expected a channel number 1..5, or 0 for none");
    fdi::MatrixX3 h(5, 3);
    if (kind == Fifth::five_principal) {
      if (g.n_main != 5 || g.n_helper != 0) return fdi_sdk::error("five_principal needs 5 main channels and no helper");
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 3; ++j) h(i, j) = g.h_main[3 * i + j];
      helper_index_ = -1;
    } else {
      if (g.n_main != 4) return fdi_sdk::error("needs 4 main channels, got " + std::to_string(g.n_main));
      if (kind == Fifth::aux_sensor && g.n_helper != 1) return fdi_sdk::error("aux_sensor needs exactly one helper (helper.count: 1)");
      if (kind == Fifth::knn_cluster && (g.n_helper < 2 || g.n_helper > 63))
        return fdi_sdk::error("knn_cluster needs 2..63 cluster members (helper.count)");
      if (kind == Fifth::knn_cluster && k_neighbors_ > static_cast<int>(g.n_helper) - 1)
        return fdi_sdk::setting_error("k_neighbors", "must be below the number of cluster members");
      if (!g.helper_axis) return fdi_sdk::error("no helper axis given");
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j) h(i, j) = g.h_main[3 * i + j];
      for (int j = 0; j < 3; ++j) h(4, j) = g.helper_axis[j];
      helper_index_ = 4;
    }
    n_helper_ = static_cast<int>(g.n_helper);
    isolator_ = std::make_unique<fdi::TriadIsolator>(
        h, helper_index_, fdi::TriadRuleParams{static_cast<int>(kappa), eps, phi, phi_pairs, static_cast<int>(tie_channel) - 1,
                                                    confirm_rule});
    return fdi_sdk::ok();
  }

  void evaluate(const fdi_epoch& e, fdi_decision& d) {
    if (!isolator_) throw std::runtime_error("evaluate before initialize");
    double m[5];
    const int n_main = helper_index_ < 0 ? 5 : 4;
    for (int i = 0; i < n_main; ++i) {
      if (!e.main_active[i]) {  // isolation needs all five; after a recovery we only report
        d = fdi_decision{};
        d.accused = -1;
        d.isolated = -1;
        return;
      }
      m[i] = e.main_deg_s[i];
    }
    d.helper_good_mask = 0;
    if (kind == Fifth::aux_sensor) m[4] = e.helper_deg_s[0];
    if (kind == Fifth::knn_cluster) {
      const fdi::KnnResult r = fdi::knn_validate(e.helper_deg_s, n_helper_, k_neighbors_, rho_);
      m[4] = r.value;
      d.helper_good_mask = r.good_mask;
    }
    d.helper_value_deg_s = helper_index_ < 0 ? 0.0 : m[4];
    fdi::IsolationOutput out;
    isolator_->step(m, out);
    d.accused = out.accused;
    d.isolated = out.isolated;
    d.confirmations = out.confirmations;
    d.confidence = out.confidence;
    d.flags = out.helper_fault ? FDI_DECISION_HELPER_FAULT : 0u;
  }

  void reset() {
    if (isolator_) isolator_->reset();
  }

 private:
  std::unique_ptr<fdi::TriadIsolator> isolator_;
  int helper_index_ = 4;
  int n_helper_ = 0;
  int k_neighbors_ = 6;
  double rho_ = 0.1;
};

}  // namespace fdi_plugins
