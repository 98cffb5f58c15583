#pragma once
// Isolation (sec. 3.3-3.4): the strategy interface the core drives, and the pure decision
// logic the thesis's strategies share (the triad rule of eq. 3.5-3.7 with kappa
// confirmations, and the kNN validation of a cluster, sec. 2.5).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fdi/model/geometry.hpp"
#include "fdi/model/calibration.hpp"
#include "fdi/model/fault_estimate.hpp"

namespace fdi {

/// One epoch as an isolation strategy sees it (filtered values).
struct IsolationEpoch {
  long k = 0;
  const double* main = nullptr;      // n_main values
  const std::uint8_t* active = nullptr;  // n_main flags
  const double* helper = nullptr;    // n_helper values, or nullptr
  bool detected = false;             // detection latched
  double statistic_deg_s = 0.0;
  const double* main_raw = nullptr;    // the same epoch unfiltered (n_main), or nullptr
  const double* helper_raw = nullptr;  // (n_helper), or nullptr
};

struct IsolationOutput {
  int accused = -1;    // sole accused this epoch (n_main = the helper), -1 none
  int isolated = -1;   // committed this epoch, -1 none
  unsigned confirmations = 0;
  double confidence = 0.0;
  std::uint64_t helper_good_mask = 0;
  double helper_value_deg_s = 0.0;
  bool helper_fault = false;
  bool members_excluded = false;  // helper_good_mask is the set of members still in use
  // Strategies that own detection (owns_detection()) report it here every epoch.
  bool fault_detected = false;
  double statistic = 0.0;   // the strategy's own test statistic (e.g. chi-square)
  double threshold = 0.0;
  // The strategy's fault estimate (parity_glr makes one), channel n_main = the helper.
  FaultEstimate fault;
  // Channels committed together this epoch (a whole unit that failed: its three axes); 0 =
  // only `isolated`. When set, `isolated` is the lowest channel in it.
  std::uint64_t isolated_mask = 0;
  // The strategy's own fused rate from the channels it trusts, calibrated (time offsets,
  // biases); when set, the pipeline's estimate is this instead of least squares on the mains.
  bool has_estimate = false;
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();
};

/// What the core needs from a strategy. Implemented over the plugin C ABI by the shell.
class IsolationStrategy {
 public:
  virtual ~IsolationStrategy() = default;
  /// false on failure, with a message in error; the caller then disables the strategy.
  virtual bool evaluate(const IsolationEpoch& epoch, IsolationOutput& out, std::string& error) = 0;
  virtual void reset() = 0;
  virtual const std::string& name() const = 0;
  /// true: evaluate() runs on every epoch and its fault_detected replaces the group's
  /// detection test (the thesis's tau); false: it runs only after that test fired.
  virtual bool owns_detection() const { return false; }
  /// The strategy's calibration estimates now; false when it makes none.
  virtual bool report(CalibrationReport& /*out*/) { return false; }
};
using StrategyFactory = std::function<std::unique_ptr<IsolationStrategy>()>;

/// Consecutive epochs with the same sole accused: the confirmation count of every isolation
/// rule here (kappa in the thesis). A gap (-1) or a change of accused starts it again.
class Confirmations {
 public:
  /// This epoch's sole accused (-1: none); returns the count, 0 when there is none.
  unsigned update(int accused) {
    if (accused < 0 || accused != current_) count_ = 0;
    current_ = accused;
    if (accused >= 0) ++count_;
    return count_;
  }
  int accused() const { return current_; }
  unsigned count() const { return count_; }
  void reset() {
    current_ = -1;
    count_ = 0;
  }

 private:
  int current_ = -1;
  unsigned count_ = 0;
};

/// Which triad pairs eq. 3.7 takes its maximum over (docs/isolation.md).
enum class PhiPairs {
  both_contain_k,  // literal formula: k not in {i, j, m, n} for both triads
  one_contains_k,  // the text's "differences that involve a measurement with sensor k":
                   // one triad with k against one without; fits tables 4.6-4.7
};

/// How the kappa confirmations are counted (docs/isolation.md, reading 3).
enum class ConfirmRule {
  consecutive,   // sec. 3.3: kappa consecutive epochs as the sole accused; a gap, a tie or a
                 // change of accused resets the count
  reset_on_tie,  // one reading of sec. 4.1.3.1 (the thesis's implementation): the kappa epochs
                 // need not be consecutive; an epoch with nobody accused keeps the count, a tie
                 // (two or more accused) or a change of accused restarts it
};

struct TriadRuleParams {
  int kappa = 10;          // confirmations
  double eps_deg_s = 0.0;  // eq. 3.6: triads without k agree within eps
  double phi_deg_s = 0.0;  // eq. 3.7: triads with k disagree by more than phi
  PhiPairs phi_pairs = PhiPairs::one_contains_k;
  /// With 5 mains (no helper): the channel (0-based) the helper-tie rule applies to, or -1
  /// (none: every tie is no decision). The thesis's tables 4.5, 4.6 and 4.8 show its 5-main
  /// runs treating sensor 5 so (docs/isolation.md); with a helper the rule always applies to it.
  int tie_channel = -1;
  ConfirmRule confirm_rule = ConfirmRule::consecutive;
};

/// The triad rule over 5 channels (4 mains + helper, or 5 mains). For every candidate k:
///   eq. 3.6: max ||w_T - w_U|| < eps over the triads T, U that exclude k;
///   eq. 3.7: max ||w_T - w_U|| > phi over the triads T, U that both contain k;
/// w_T = H_T^-1 m_T (eq. 3.5). k is isolated after kappa consecutive epochs as the sole
/// accused; a gap or a change of accused resets the count (ConfirmRule::reset_on_tie: a gap
/// keeps it). The helper confirmed as sole
/// accused sets helper_fault (a helper-suspect report) and is never committed.
/// Helper tie (documented in docs/isolation.md): when exactly one main and the helper are
/// accused together, the main is taken as the accused (with 5 mains, for the channel
/// TriadRuleParams::tie_channel names, if any). Read literally, (3.6)-(3.7) accuse
/// both whenever eps > ~1.22 |fault|, because the helper's own test compares only main
/// triads, which then agree within eps merely because the fault is small against eps; the
/// main's accusation is the stronger evidence, and the helper is never a navigation sensor.
class TriadIsolator {
 public:
  /// h: 5 x 3 (rows = channels). helper_index: the helper's row, or -1 (5 mains).
  TriadIsolator(const MatrixX3& h, int helper_index, TriadRuleParams params);
  /// Accusations of this epoch without touching the confirmation state: bit k set = accused.
  unsigned accusations(const double* m) const;
  /// The sole accused after the helper-tie rule, or -1.
  int sole_accused(unsigned mask) const;
  /// Streams one epoch: updates the confirmation count, sets out.accused/isolated/confirmations.
  void step(const double* m, IsolationOutput& out);
  void reset();
  const TriadRuleParams& params() const { return params_; }
  /// Largest triad-pair difference that excludes / contains candidate k (for tests and reports).
  void candidate_spreads(const double* m, int k, double& without_k, double& with_k) const;

 private:
  void triad_estimates(const double* m, double* w) const;  // 10 x 3
  int helper_;
  int tie_;  // the channel the helper-tie rule applies to (the helper, or tie_channel), or -1
  TriadRuleParams params_;
  std::vector<std::array<int, 3>> triads_;       // channel indices of each triad
  std::vector<Eigen::Matrix3d> inverses_;        // H_T^-1
  std::vector<std::vector<std::pair<int, int>>> pairs_without_;  // per candidate
  std::vector<std::vector<std::pair<int, int>>> pairs_with_;
  Confirmations confirm_;
};

/// kNN validation of a cluster (sec. 2.5, 3.4): member i is good if at least k other members
/// lie within rho of it. The 5th measurement is the mean of the good members, or the median
/// of all members when none is good.
struct KnnResult {
  double value = 0.0;
  std::uint64_t good_mask = 0;
  int good_count = 0;
};
KnnResult knn_validate(const double* x, int n, int k_neighbors, double rho_deg_s);

}  // namespace fdi
