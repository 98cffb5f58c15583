// parity_vote: an example isolation strategy built out of tree against the installed SDK.
//
// After the host's detection test fires, each epoch it asks the whitened parity space of all
// channels (mains and the helper, each weighted by its noise sigma) which single channel best
// explains the parity vector (the GLR, fdi::ParitySpace::glr). That channel is this epoch's
// vote if its GLR beats the runner-up by `margin` (a ratio: ambiguous epochs cast no vote);
// `kappa` consecutive votes for the same channel isolate it. It needs at least 5 channels
// whose signatures are pairwise distinguishable (5 mains, or 4 mains + a helper off their
// triads); with 4 channels every fault looks alike, and initialize() says so.
#include <fdi/plugin_params.hpp>
#include <fdi/plugin_sdk.h>
#include <fdi/runtime/isolation.hpp>  // fdi::Confirmations
#include <fdi/runtime/parity.hpp>     // fdi::ParitySpace

#include <memory>
#include <string>
#include <vector>

namespace {

class ParityVote {
 public:
  fdi_sdk::Error initialize(const fdi_group_info& g) {
    const fdi_sdk::Params p(g);
    if (auto e = p.unknown_keys({"kappa", "margin"}); e.failed()) return e;
    double kappa = 10;
    if (auto e = p.number("kappa", kappa, 1, 100000, false); e.failed()) return e;
    if (auto e = p.number("margin", margin_, 1, 1e6, false); e.failed()) return e;
    kappa_ = static_cast<unsigned>(kappa);
    n_main_ = static_cast<int>(g.n_main);
    n_helper_ = g.n_helper > 0 ? 1 : 0;  // one helper channel: the aux sensor (a cluster is not handled)
    if (g.n_helper > 1) return fdi_sdk::error("parity_vote takes no cluster helper (helper.count must be 0 or 1)");
    const int n = n_main_ + n_helper_;
    if (n < 5) return fdi_sdk::error("needs at least 5 channels, got " + std::to_string(n) + " (4 cannot isolate)");
    fdi::MatrixX3 h(n, 3);
    std::vector<double> sigma(static_cast<std::size_t>(n));
    for (int i = 0; i < n_main_; ++i) {
      for (int j = 0; j < 3; ++j) h(i, j) = g.h_main[3 * i + j];
      sigma[static_cast<std::size_t>(i)] = g.main_noise_sigma_deg_s[i];
    }
    if (n_helper_) {
      if (!g.helper_axis) return fdi_sdk::error("no helper axis given");
      for (int j = 0; j < 3; ++j) h(n_main_, j) = g.helper_axis[j];
      sigma[static_cast<std::size_t>(n_main_)] = g.helper_noise_sigma_deg_s;
    }
    for (double s : sigma)
      if (!(s > 0)) return fdi_sdk::error("every channel needs a noise sigma > 0 (the whitening divides by it)");
    ps_ = std::make_unique<fdi::ParitySpace>(h, sigma);
    if (!ps_->ambiguous_pairs(1e-6).empty())
      return fdi_sdk::error("two channels have parallel fault signatures: a fault in one cannot be told from the other");
    m_.assign(static_cast<std::size_t>(n), 0.0);
    return fdi_sdk::ok();
  }

  void evaluate(const fdi_epoch& e, fdi_decision& d) {
    for (int i = 0; i < n_main_; ++i) {
      if (!e.main_active[i]) return;  // after an isolation this example only reports (host defaults)
      m_[static_cast<std::size_t>(i)] = e.main_deg_s[i];
    }
    if (n_helper_) m_[static_cast<std::size_t>(n_main_)] = e.helper_deg_s[0];
    ps_->glr(ps_->parity(m_.data()), stat_, size_);
    int best = 0, second = -1;
    for (int j = 1; j < stat_.size(); ++j) {
      if (stat_(j) > stat_(best)) {
        second = best;
        best = j;
      } else if (second < 0 || stat_(j) > stat_(second)) {
        second = j;
      }
    }
    const bool clear = second < 0 || stat_(best) > margin_ * stat_(second);
    const int vote = clear ? best : -1;
    const unsigned count = votes_.update(vote);
    d.accused = vote;
    d.confirmations = count;
    d.confidence = static_cast<double>(count) / kappa_;
    if (vote >= 0 && count >= kappa_) {
      d.isolated = vote;  // n_main = the helper: the host reports it and isolates no main
      if (vote == n_main_) d.flags |= FDI_DECISION_HELPER_FAULT;
      d.fault.channel = vote;
      d.fault.fault_class = FDI_FAULT_NONE;  // it votes; it does not classify
      d.fault.magnitude_deg_s = size_(vote);
    }
  }

  void reset() { votes_.reset(); }

 private:
  std::unique_ptr<fdi::ParitySpace> ps_;
  fdi::Confirmations votes_;
  Eigen::VectorXd stat_, size_;
  std::vector<double> m_;
  unsigned kappa_ = 10;
  double margin_ = 1.2;
  int n_main_ = 0;
  int n_helper_ = 0;
};

}  // namespace

FDI_DEFINE_PLUGIN(ParityVote, "parity_vote")
