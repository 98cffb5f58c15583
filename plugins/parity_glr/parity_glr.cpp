// Strategy 'parity_glr' (beyond the thesis; docs/parity.md). It owns detection:
//   - the 5th measurement (aux sensor, or the mean of the cluster members) and the active
//     mains, unfiltered, are whitened by their noise sigmas from the sensor specs;
//   - calibration: for the first calibration_s of healthy data the mean parity vector is
//     estimated (it holds every channel's turn-on bias, the aux's 100x larger one included)
//     and subtracted from then on; while healthy it follows the bias random walks slowly
//     (time constant tracking_s);
//   - detection: window * |mean parity|^2 over window_s, against the chi-square threshold of
//     the false-alarm budget (false_alarms_per_hour, at one test per epoch);
//   - isolation: GLR over single-channel hypotheses on the parity mean since the estimated
//     onset (evidence grows while the fault lasts), with the offset estimate's error in the
//     likelihood; the best must beat the second by margin (a log-likelihood-ratio gap) for
//     confirm_epochs in a row; a helper found faulty is reported (FDI_DECISION_HELPER_FAULT
//     and isolated = n_main), never a main; a cluster's members are tested one by one and a
//     faulty one excluded (FDI_DECISION_MEMBERS_EXCLUDED);
//   - fault estimate: the onset (step GLR over the last window), and the most likely channel's
//     fault history since then fitted as c0 + c1 t (step, ramp, noise increase; spike when the
//     test stops firing while the fault state holds; stuck when the raw output stops changing,
//     stuck_epochs in a row).
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "fdi/runtime/isolation.hpp"  // Confirmations
#include "fdi/runtime/parity.hpp"
#include "fdi/plugin_sdk.h"
#include "fdi/plugin_params.hpp"

namespace {

/// Health of the members of a cluster helper (n_helper > 1): each member against the mean of
/// the others, with its own bias (relative to the cluster, calibrated and tracked like the
/// parity offset), tested over the window with a chi-square(1) threshold from the same
/// false-alarm budget shared by the members; a member that fails for confirm_epochs in a row
/// is excluded for good. The cluster's value is the mean of the good members, each corrected
/// by its bias, so that it keeps the all-member mean's bias and the parity offset stays valid.
class ClusterMembers {
 public:
  void reset(int n, double sigma, int window, double memory_epochs, double threshold, unsigned confirm) {
    n_ = n;
    n_good_ = n;
    sigma_ = sigma;
    threshold_ = threshold;
    confirm_ = confirm;
    good_.assign(static_cast<std::size_t>(n), 1);
    bias_.reset(n, memory_epochs);
    test_ = std::make_unique<fdi::ParityDetector>(n, window, threshold);
    corrected_.assign(static_cast<std::size_t>(n), 0.0);
    residual_ = Eigen::VectorXd::Zero(n);
    target_ = Eigen::VectorXd::Zero(n);
    confirmations_.reset();
  }
  int good() const { return n_good_; }
  int accused() const { return confirmations_.accused(); }  // member failing its test now, -1 none
  std::uint64_t good_mask() const {
    std::uint64_t m = 0;
    for (int i = 0; i < n_ && i < 64; ++i)
      if (good_[static_cast<std::size_t>(i)]) m |= std::uint64_t{1} << i;
    return m;
  }
  /// One epoch of member values: returns the cluster's value (mean of the good members,
  /// bias-corrected); `calibrating` while the group's offset calibrates, `healthy` while no
  /// fault is detected (the biases are tracked then). A member failing its test for confirm
  /// epochs in a row is excluded (good() drops).
  double update(const double* x, bool calibrating, bool healthy) {
    double total = 0.0;
    for (int i = 0; i < n_; ++i) {
      const auto u = static_cast<std::size_t>(i);
      corrected_[u] = x[i] - bias_.offset()(i);
      if (good_[u]) total += corrected_[u];
    }
    const double value = total / static_cast<double>(n_good_);
    if (n_good_ < 3) return value;  // two members cannot tell which one is wrong
    // residual of each good member against the mean of the others (variance
    // sigma^2 (1 + 1/(good-1))); an excluded member's stays 0 and its bias frozen
    for (int i = 0; i < n_; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double others = (total - corrected_[u]) / static_cast<double>(n_good_ - 1);
      residual_(i) = good_[u] ? corrected_[u] - others : 0.0;
      target_(i) = bias_.offset()(i) + residual_(i);  // the member's bias that would make it zero
    }
    test_->update(residual_);  // its window means, per member
    const double var = sigma_ * sigma_ * (1.0 + 1.0 / static_cast<double>(n_good_ - 1));
    double best = 0.0;
    int best_i = -1;
    for (int i = 0; i < n_; ++i) {
      const double mean = test_->mean()(i);
      const double t = static_cast<double>(test_->count()) * mean * mean / var;  // ~ chi2(1) when healthy
      if (good_[static_cast<std::size_t>(i)] && t > best) {
        best = t;
        best_i = i;
      }
    }
    if (calibrating || (healthy && best <= threshold_)) bias_.update(target_);
    if (calibrating) return value;
    const int acc = best > threshold_ ? best_i : -1;
    if (confirmations_.update(acc) >= confirm_) {
      good_[static_cast<std::size_t>(acc)] = 0;
      --n_good_;
      test_->reset();
      confirmations_.reset();
    }
    return value;
  }

 private:
  int n_ = 0, n_good_ = 0;
  double sigma_ = 1.0, threshold_ = 1.0;
  unsigned confirm_ = 1;
  std::vector<std::uint8_t> good_;
  fdi::ParityOffset bias_;                    // per member, relative to the cluster (the same estimator)
  std::unique_ptr<fdi::ParityDetector> test_; // the residuals' window, per member
  fdi::Confirmations confirmations_;
  std::vector<double> corrected_;
  Eigen::VectorXd residual_, target_;
};

class ParityGlr {
 public:
  fdi_sdk::Error initialize(const fdi_group_info& g) {
    const fdi_sdk::Params p(g);
    if (auto e = p.unknown_keys({"false_alarms_per_hour", "window_s", "calibration_s", "tracking_s", "margin", "confirm_epochs",
                                    "stuck_epochs"});
        e.failed())
      return e;
    if (auto e = p.number("tracking_s", tracking_s_, 1, 1e6, false); e.failed()) return e;
    double confirm = 10;
    if (auto e = p.number("false_alarms_per_hour", fa_per_hour_, 1e-9, 1e6, false); e.failed()) return e;
    if (auto e = p.number("window_s", window_s_, 1e-3, 3600, false); e.failed()) return e;
    if (auto e = p.number("calibration_s", calibration_s_, 0.1, 3600, false); e.failed()) return e;
    if (auto e = p.number("margin", margin_, 0, 1e6, false); e.failed()) return e;
    if (auto e = p.number("confirm_epochs", confirm, 1, 100000, false); e.failed()) return e;
    confirm_ = static_cast<unsigned>(confirm);
    double stuck = static_cast<double>(stuck_epochs_);
    if (auto e = p.number("stuck_epochs", stuck, 2, 1e6, false); e.failed()) return e;
    stuck_epochs_ = static_cast<long>(stuck);
    n_main_ = static_cast<int>(g.n_main);
    n_helper_ = static_cast<int>(g.n_helper);
    if (n_main_ < 4 && n_helper_ == 0) return fdi_sdk::error("needs at least 4 channels (mains + helper)");
    if (n_helper_ > 0 && !g.helper_axis) return fdi_sdk::error("no helper axis given");
    h_main_.resize(n_main_, 3);
    for (int i = 0; i < n_main_; ++i)
      for (int j = 0; j < 3; ++j) h_main_(i, j) = g.h_main[3 * i + j];
    sigma_main_.assign(g.main_noise_sigma_deg_s, g.main_noise_sigma_deg_s + n_main_);
    for (double s : sigma_main_)
      if (!(s > 0)) return fdi_sdk::error("every main sensor needs a noise sigma > 0 (the whitening divides by it)");
    if (n_helper_ > 0) {
      axis_ = Eigen::Vector3d(g.helper_axis[0], g.helper_axis[1], g.helper_axis[2]);
      sigma_member_ = g.helper_noise_sigma_deg_s;
      if (!(sigma_member_ > 0)) return fdi_sdk::error("the helper needs a noise sigma > 0");
    }
    rate_hz_ = g.sample_rate_hz;
    window_ = std::max(1, static_cast<int>(std::lround(window_s_ * rate_hz_)));
    calib_n_ = std::max(1L, std::lround(calibration_s_ * rate_hz_));
    per_test_ = fdi::per_test_probability(fa_per_hour_, rate_hz_);
    if (!(per_test_ < 0.5)) return fdi_sdk::setting_error("false_alarms_per_hour", "the budget is larger than one alarm every two epochs");
    if (n_helper_ > 1)  // the members share the budget (one test each per epoch)
      member_threshold_ = fdi::chi_square_threshold(1, per_test_ / n_helper_);
    last_.assign(static_cast<std::size_t>(n_main_ + 1), 0.0);
    have_last_.assign(static_cast<std::size_t>(n_main_ + 1), 0);
    repeats_.assign(static_cast<std::size_t>(n_main_ + 1), 0);
    reset();
    return fdi_sdk::ok();
  }

  void reset() {
    if (n_helper_ > 1)
      members_.reset(n_helper_, sigma_member_, window_, tracking_s_ * rate_hz_, member_threshold_, confirm_);
    ps_.reset();
    det_.reset();
    built_.clear();
    seen_.clear();
    confirmations_.reset();
    std::fill(have_last_.begin(), have_last_.end(), 0);
    std::fill(repeats_.begin(), repeats_.end(), 0);
  }

  void evaluate(const fdi_epoch& e, fdi_decision& d) {
    const bool helper = n_helper_ > 0 && e.helper_deg_s != nullptr;
    // Raw samples: the chi-square statistics assume the white noise of the specs; the
    // thesis's filters (recursive median, WMA) correlate it in time.
    const bool raw = e.main_raw_deg_s != nullptr && (!helper || e.helper_raw_deg_s != nullptr);
    const double* mains = raw ? e.main_raw_deg_s : e.main_deg_s;
    const double* helpers = raw ? e.helper_raw_deg_s : e.helper_deg_s;
    double helper_value = 0.0;
    if (helper && n_helper_ > 1) {
      helper_value = members_.update(helpers, offset_.samples() < calib_n_, !in_fault_);
      d.helper_good_mask = members_.good_mask();
      d.flags |= FDI_DECISION_MEMBERS_EXCLUDED;
    } else if (helper) {
      helper_value = helpers[0];
    }
    // the channel set: active mains, and how many helper sensors make the helper value (a
    // cluster member excluded changes its noise, so its whitening)
    key_.assign(e.main_active, e.main_active + n_main_);  // members: no allocation per epoch
    key_.push_back(static_cast<std::uint8_t>(!helper ? 0 : n_helper_ > 1 ? members_.good() : 1));
    if (key_ != built_) build(key_);
    d.detection_threshold = threshold_;
    if (!ps_) return;  // fewer than 4 channels left: nothing to test
    std::vector<double>& m = m_;
    m.clear();
    for (int i = 0; i < n_main_; ++i)
      if (e.main_active[i]) m.push_back(mains[i]);
    if (helper) {
      m.push_back(helper_value);
      d.helper_value_deg_s = helper_value;
    }
    // raw outputs that stop changing (a stuck sensor; white noise never repeats exactly)
    for (std::size_t i = 0; i < m.size(); ++i) {
      const int c = chan_[i];
      const std::size_t u = static_cast<std::size_t>(c);
      repeats_[u] = (have_last_[u] && m[i] == last_[u]) ? repeats_[u] + 1 : 0;
      last_[u] = m[i];
      have_last_[u] = 1;
    }
    const Eigen::VectorXd p = ps_->parity(m.data());
    if (offset_.samples() < calib_n_) {  // healthy calibration of the parity offset (all turn-on biases)
      offset_.update(p);
      return;
    }
    const Eigen::VectorXd q = p - offset_.offset();
    const bool fired = det_->update(q);  // its window is also what the onset is looked for in
    d.detection_statistic = det_->statistic();
    // The fault state is the strategy's own: set when the test fires, released when the
    // statistic has stayed below half the threshold for two windows (a transient, or a false
    // alarm: the accumulated evidence is then dropped rather than allowed to pick a culprit).
    if (fired) {
      quiet_ = 0;
      in_fault_ = true;
    } else if (in_fault_ && det_->statistic() < 0.5 * threshold_ && ++quiet_ >= 2 * window_) {
      in_fault_ = false;
    }
    d.fault_detected = in_fault_ ? 1 : 0;
    if (!in_fault_) {
      // healthy: the offset follows the slow bias random walks (time constant tracking_s)
      // (a growing average first, as long as it is shorter than tracking_s: the calibration
      // goes on while the group is healthy)
      offset_.update(p);
      evidence_open_ = false;
      confirmations_.reset();
      return;
    }
    // Evidence for isolation accumulates from the estimated onset on: a persistent fault's GLR
    // gap grows with time, so mains that differ only through the noisy aux get separated.
    if (!evidence_open_) {
      start_evidence(static_cast<long>(e.k));
    } else {
      evidence_.add(q);
    }
    if (ps_->dof() < 2) return;  // one dof detects, cannot isolate
    Eigen::VectorXd stat, mag;
    const auto n = static_cast<double>(evidence_.samples());
    ps_->glr(evidence_.sum() / n, stat, mag);
    // The mean since the onset is b s_j + (its noise, variance 1/n) - (the offset's error,
    // variance offset_.error_variance() per component, fixed for the whole fault): the likelihood uses
    // both, so evidence stops growing once the offset's error dominates, instead of letting a
    // small fault and a slightly wrong offset add up to a confident wrong isolation. The
    // offset's error is that of the calibration's average (1/n per component), and later of the
    // tracking's exponential average.
    stat /= 1.0 / n + offset_.error_variance();
    int best = -1, second = -1;
    for (int j = 0; j < stat.size(); ++j) {
      if (best < 0 || stat(j) > stat(best)) {
        second = best;
        best = j;
      } else if (second < 0 || stat(j) > stat(second)) {
        second = j;
      }
    }
    const bool clear = best >= 0 && (second < 0 || stat(best) - stat(second) >= margin_);
    const int acc = clear ? chan_[static_cast<std::size_t>(best)] : -1;
    const unsigned count = confirmations_.update(acc);
    d.accused = acc;
    d.confirmations = count;
    d.confidence = std::min(1.0, static_cast<double>(count) / confirm_);
    if (best >= 0) {
      const int c = chan_[static_cast<std::size_t>(best)];
      const bool transient = det_->statistic() < threshold_;
      const bool stuck = repeats_[static_cast<std::size_t>(c)] + 1 >= stuck_epochs_;
      const fdi::FaultEstimate est = evidence_.classify(ps_->signatures().col(best), transient, stuck);
      d.fault.channel = c;
      d.fault.fault_class = static_cast<std::uint32_t>(est.kind);
      d.fault.onset_k = est.onset_k;
      d.fault.magnitude_deg_s = est.magnitude;
      d.fault.slope_deg_s2 = est.slope_per_s;
    }
    // a cluster whose member is failing its own test is not isolated as a whole: that member
    // is about to be excluded, and the cluster kept
    const bool member_pending = acc == n_main_ && n_helper_ > 1 && members_.accused() >= 0;
    if (acc >= 0 && count >= confirm_ && !member_pending) {
      d.isolated = acc;
      if (acc == n_main_) d.flags |= FDI_DECISION_HELPER_FAULT;
    }
  }

 private:
  // The parity space of the channels in `key` (and the current helper sigma). A calibrated
  // offset is carried over rather than calibrated again: the biases are the same, only the
  // channel set (an isolation, the helper lost) or the helper's noise (a cluster member
  // excluded) changed, so the minimum-norm bias vector that explains the old offset is seen
  // through the new space (any H x part it lacks is invisible to both). The fault test starts
  // afresh: its window was in the old space.
  void build(const std::vector<std::uint8_t>& key) {
    const std::unique_ptr<fdi::ParitySpace> old = std::move(ps_);
    const std::vector<int> old_chan = chan_;
    bool carry = old && offset_.samples() >= calib_n_;
    if (carry) remember(built_, offset_);
    Eigen::VectorXd beta;
    if (carry) {
      const Eigen::MatrixXd& s_old = old->signatures();  // p = S m
      beta = s_old.transpose() * (s_old * s_old.transpose()).ldlt().solve(offset_.offset());
    }
    built_ = key;
    chan_.clear();
    std::vector<double> sig;
    std::vector<Eigen::RowVector3d> rows;
    for (int i = 0; i < n_main_; ++i)
      if (key[static_cast<std::size_t>(i)]) {
        rows.push_back(h_main_.row(i));
        sig.push_back(sigma_main_[static_cast<std::size_t>(i)]);
        chan_.push_back(i);
      }
    if (key.back()) {  // the helper: the mean of key.back() sensors
      rows.push_back(axis_.transpose());
      sig.push_back(sigma_member_ / std::sqrt(static_cast<double>(key.back())));
      chan_.push_back(n_main_);
    }
    if (rows.size() < 4) return;
    fdi::MatrixX3 h(static_cast<Eigen::Index>(rows.size()), 3);
    for (std::size_t r = 0; r < rows.size(); ++r) h.row(static_cast<Eigen::Index>(r)) = rows[r];
    ps_ = std::make_unique<fdi::ParitySpace>(h, sig);
    threshold_ = fdi::chi_square_threshold(ps_->dof(), per_test_);
    det_ = std::make_unique<fdi::ParityDetector>(ps_->dof(), window_, threshold_);
    Eigen::VectorXd b(static_cast<Eigen::Index>(chan_.size()));
    for (std::size_t r = 0; carry && r < chan_.size(); ++r) {
      const auto it = std::find(old_chan.begin(), old_chan.end(), chan_[r]);
      if (it == old_chan.end()) carry = false;
      else b(static_cast<Eigen::Index>(r)) = beta(static_cast<Eigen::Index>(it - old_chan.begin()));
    }
    // a channel set seen before (a main back from a gap): its own offset, as it was
    if (const fdi::ParityOffset* seen = recall(key)) offset_ = *seen;
    else if (carry) offset_.rebase(ps_->signatures() * b);
    else offset_.reset(ps_->dof(), tracking_s_ * rate_hz_);
    evidence_open_ = false;
    in_fault_ = false;
    quiet_ = 0;
    confirmations_.reset();
  }

  // Calibrated offsets of the channel sets met so far (a main that drops out for a gap and comes
  // back returns to a set whose offset is known; the biases have only random-walked since).
  void remember(const std::vector<std::uint8_t>& key, const fdi::ParityOffset& o) {
    for (auto& s : seen_)
      if (s.key == key) {
        s.offset = o;
        return;
      }
    seen_.push_back({key, o});
  }
  const fdi::ParityOffset* recall(const std::vector<std::uint8_t>& key) const {
    for (const auto& s : seen_)
      if (s.key == key) return &s.offset;
    return nullptr;
  }

  // Onset of a detected fault: the start of the suffix of the last window whose mean is the
  // most significant, argmax_k |sum_{i>=k} p_i|^2 / (n - k + 1) (the GLR of a step starting at
  // k, Willsky & Jones). Isolation evidence accumulates from there: starting from the whole
  // detecting window instead would mix up to window_s of pre-fault noise into it.
  void start_evidence(long k_now) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(ps_->dof());
    double best = -1.0;
    int best_n = 0;
    for (int i = 1; i <= det_->count(); ++i) {  // newest first
      sum += det_->newest(i);
      const double s = sum.squaredNorm() / i;
      if (s > best) {
        best = s;
        best_n = i;
      }
    }
    evidence_.reset(ps_->dof(), k_now - best_n + 1, 1.0 / rate_hz_);
    for (int i = best_n; i >= 1; --i) evidence_.add(det_->newest(i));  // in time order
    evidence_open_ = true;
  }

  // settings
  double fa_per_hour_ = 0.01;  // 0/300 false alarms in 600 s runs needs far less than 1 per hour
  double window_s_ = 0.5;
  double calibration_s_ = 5.0;
  double tracking_s_ = 30.0;   // healthy offset tracking time constant
  double margin_ = 13.8;       // 2 ln(1000): the best hypothesis 1000x more likely than the next
  unsigned confirm_ = 10;
  long stuck_epochs_ = 10;  // identical raw outputs in a row that make a fault 'stuck'
  // group
  int n_main_ = 0, n_helper_ = 0;
  fdi::MatrixX3 h_main_;
  Eigen::Vector3d axis_ = Eigen::Vector3d::Zero();
  std::vector<double> sigma_main_;
  double sigma_member_ = 0.0;   // of one helper sensor (the helper value: the mean of the good ones)
  double member_threshold_ = 0.0;
  ClusterMembers members_;
  double rate_hz_ = 100.0;
  int window_ = 50;
  long calib_n_ = 500;
  double per_test_ = 0.0;
  // state
  std::vector<std::uint8_t> built_;
  std::vector<std::uint8_t> key_;  // this epoch's channel set
  std::vector<double> m_;          // this epoch's measurements, in parity-space order
  std::vector<int> chan_;  // parity channel -> decision channel (main index, or n_main = helper)
  std::unique_ptr<fdi::ParitySpace> ps_;
  std::unique_ptr<fdi::ParityDetector> det_;
  double threshold_ = 0.0;
  fdi::ParityOffset offset_;  // healthy parity offset (every bias), calibrated then tracked
  struct Seen {
    std::vector<std::uint8_t> key;
    fdi::ParityOffset offset;
  };
  std::vector<Seen> seen_;          // offsets of the channel sets met before
  fdi::FaultEvidence evidence_;     // since the estimated onset: isolation and the fault estimate
  bool evidence_open_ = false;
  std::vector<double> last_;        // per decision channel: last raw value
  std::vector<std::uint8_t> have_last_;
  std::vector<long> repeats_;       // identical raw values in a row
  bool in_fault_ = false;
  long quiet_ = 0;
  fdi::Confirmations confirmations_;  // of the best hypothesis
};

}  // namespace

FDI_DEFINE_PLUGIN_WITH_CAPS(ParityGlr, "parity_glr", FDI_CAP_OWNS_DETECTION)
