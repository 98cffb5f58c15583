#include "fdi/runtime/isolation.hpp"

#include <algorithm>
#include <cmath>

#include "fdi/model/error.hpp"
#include "fdi/runtime/filters.hpp"

namespace fdi {

TriadIsolator::TriadIsolator(const MatrixX3& h, int helper_index, TriadRuleParams params)
    : helper_(helper_index), tie_(helper_index >= 0 ? helper_index : params.tie_channel), params_(params) {
  if (h.rows() != 5) throw ModelError("the triad rule needs exactly 5 channels, got " + std::to_string(h.rows()));
  if (helper_index < -1 || helper_index > 4) throw ModelError("helper index out of range");
  if (params.tie_channel < -1 || params.tie_channel > 4) throw ModelError("tie channel out of range");
  if (helper_index >= 0 && params.tie_channel >= 0 && params.tie_channel != helper_index)
    throw ModelError("with a helper, the tie rule applies to the helper only");
  if (params.kappa < 1) throw ModelError("kappa must be >= 1");
  if (!(params.eps_deg_s > 0.0) || !(params.phi_deg_s > 0.0)) throw ModelError("eps and phi must be > 0");
  validate_geometry(h);
  triads_ = triads_of(5);
  for (const auto& t : triads_) inverses_.push_back(triad_matrix(h, t).inverse());  // eq. 3.5: H_T^+ = H_T^-1
  const int nt = static_cast<int>(triads_.size());
  auto contains = [&](int t, int k) {
    return triads_[t][0] == k || triads_[t][1] == k || triads_[t][2] == k;
  };
  pairs_without_.resize(5);
  pairs_with_.resize(5);
  for (int k = 0; k < 5; ++k)
    for (int t = 0; t < nt; ++t)
      for (int u = t + 1; u < nt; ++u) {
        const bool ct = contains(t, k);
        const bool cu = contains(u, k);
        if (!ct && !cu) pairs_without_[k].push_back({t, u});
        const bool take = params_.phi_pairs == PhiPairs::both_contain_k ? (ct && cu) : (ct != cu);
        if (take) pairs_with_[k].push_back({t, u});
      }
}

void TriadIsolator::triad_estimates(const double* m, double* w) const {
  for (std::size_t t = 0; t < triads_.size(); ++t) {
    const auto& tr = triads_[t];
    const Eigen::Vector3d v(m[tr[0]], m[tr[1]], m[tr[2]]);
    const Eigen::Vector3d e = inverses_[t] * v;
    w[3 * t] = e(0);
    w[3 * t + 1] = e(1);
    w[3 * t + 2] = e(2);
  }
}

namespace {
double max_pair_sq(const double* w, const std::vector<std::pair<int, int>>& pairs) {
  double mx = 0.0;
  for (const auto& [t, u] : pairs) {
    const double dx = w[3 * t] - w[3 * u];
    const double dy = w[3 * t + 1] - w[3 * u + 1];
    const double dz = w[3 * t + 2] - w[3 * u + 2];
    mx = std::max(mx, dx * dx + dy * dy + dz * dz);
  }
  return mx;
}
}  // namespace

void TriadIsolator::candidate_spreads(const double* m, int k, double& without_k, double& with_k) const {
  double w[30];
  triad_estimates(m, w);
  without_k = std::sqrt(max_pair_sq(w, pairs_without_[k]));
  with_k = std::sqrt(max_pair_sq(w, pairs_with_[k]));
}

unsigned TriadIsolator::accusations(const double* m) const {
  double w[30];
  triad_estimates(m, w);
  const double eps2 = params_.eps_deg_s * params_.eps_deg_s;
  const double phi2 = params_.phi_deg_s * params_.phi_deg_s;
  unsigned mask = 0;
  for (int k = 0; k < 5; ++k) {
    if (max_pair_sq(w, pairs_without_[k]) < eps2 &&  // eq. 3.6
        max_pair_sq(w, pairs_with_[k]) > phi2)        // eq. 3.7
      mask |= 1u << k;
  }
  return mask;
}

int TriadIsolator::sole_accused(unsigned mask) const {
  if (mask == 0) return -1;
  if (tie_ >= 0 && (mask & (1u << tie_)) && mask != (1u << tie_)) {
    const unsigned others = mask & ~(1u << tie_);
    if ((others & (others - 1)) == 0) mask = others;  // helper tie: exactly one other with it
  }
  if ((mask & (mask - 1)) != 0) return -1;  // two or more accused: no decision
  int k = 0;
  while (!(mask & (1u << k))) ++k;
  return k;
}

void TriadIsolator::step(const double* m, IsolationOutput& out) {
  const unsigned mask = accusations(m);
  const int acc = sole_accused(mask);
  // reset_on_tie: an epoch with nobody accused neither counts nor resets (sec. 4.1.3.1)
  const bool hold = mask == 0 && params_.confirm_rule == ConfirmRule::reset_on_tie;
  const unsigned count = hold ? confirm_.count() : confirm_.update(acc);
  out.accused = acc;
  out.confirmations = count;
  out.confidence = std::min(1.0, static_cast<double>(count) / params_.kappa);
  const bool confirmed = acc >= 0 && count >= static_cast<unsigned>(params_.kappa);
  // The helper confirmed as sole accused is reported, never committed: it is not a navigation
  // sensor, and the thesis has no recovery for it (sec. 3.3). Isolation of the mains goes on.
  out.helper_fault = confirmed && acc == helper_;
  out.isolated = confirmed && acc != helper_ ? acc : -1;
}

void TriadIsolator::reset() { confirm_.reset(); }

KnnResult knn_validate(const double* x, int n, int k_neighbors, double rho) {
  KnnResult r;
  if (n <= 0) return r;
  int near[kMaxMedianWindow] = {0};
  const int nn = std::min(n, kMaxMedianWindow);  // members beyond 63 are ignored (validated upstream)
  for (int i = 0; i < nn; ++i)
    for (int j = i + 1; j < nn; ++j)
      if (std::abs(x[i] - x[j]) < rho) {
        ++near[i];
        ++near[j];
      }
  double sum = 0.0;
  for (int i = 0; i < nn; ++i)
    if (near[i] >= k_neighbors) {
      r.good_mask |= std::uint64_t{1} << i;
      ++r.good_count;
      sum += x[i];
    }
  r.value = r.good_count > 0 ? sum / r.good_count : median_of(x, nn);
  return r;
}

}  // namespace fdi
