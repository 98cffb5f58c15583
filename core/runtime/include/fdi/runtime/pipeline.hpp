#pragma once
// The streaming FDI chain for one group, as the service and the Monte Carlo runner drive it:
// filters -> detection -> isolation (only after detection) -> recovery (sec. 3.5).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fdi/runtime/detection.hpp"
#include "fdi/runtime/filters.hpp"
#include "fdi/runtime/isolation.hpp"
#include "fdi/model/group_model.hpp"

namespace fdi {

struct PipelineOutput {
  bool ready = false;               // filters warmed up: the fields below are valid
  long filtered_k = -1;             // epoch the filtered values belong to (k - delay)
  double statistic_deg_s = 0.0;     // detection statistic (the strategy's own if it owns detection)
  double threshold = 0.0;           // what the statistic is compared with (tau, or the strategy's)
  bool alarm = false;               // statistic > tau this epoch
  bool detected = false;            // latched since the last isolation
  int isolated_now = -1;            // channel isolated on this epoch
  std::vector<int> isolated;        // all channels isolated so far, in order
  bool can_detect = true;           // >= 4 usable mains (active, present, filters warm)
  int usable_mains = 0;             // mains in this epoch's estimate
  std::uint64_t used_mask = 0;      // bit i: main i is in the estimate
  bool isolation_paused = false;    // a helper channel was missing: isolation not evaluated
  Eigen::Vector3d estimate_deg_s = Eigen::Vector3d::Zero();  // least squares on the active mains
  double gdop = 0.0;                // of the active mains
  /// Covariance of estimate_deg_s [(deg/s)^2]: the noise seen times the geometry,
  /// sigma^2 (H_used^T H_used)^-1, sigma^2 the least-squares residual's variance per channel
  /// (|r|^2 / (n_used - 3), averaged over about 1 s); zero until a residual was seen (3 mains).
  Eigen::Matrix3d estimate_cov_deg2_s2 = Eigen::Matrix3d::Zero();
  IsolationOutput isolation;        // the strategy's last answer
  bool strategy_disabled = false;
  std::string strategy_error;       // why it was disabled
};

class FdiPipeline {
 public:
  /// strategy may be null (detection and estimation only).
  FdiPipeline(const GroupModel& group, std::unique_ptr<IsolationStrategy> strategy);
  /// One epoch: n_main raw main samples and helper_count raw helper samples.
  /// present (optional, n_main + helper_count flags): a channel whose sample is missing or was
  /// rejected this epoch. It leaves the estimate and detection until its filter, restarted,
  /// is warm again; its value is not read.
  const PipelineOutput& step(long k, const double* main_raw, const double* helper_raw,
                             const std::uint8_t* present = nullptr);
  /// Restarts every filter and the strategy (a publisher restart: the aligner resynced; the
  /// assembly may have new turn-on biases); isolations are kept.
  void restart_filters();
  int main_count() const { return n_; }
  const PipelineOutput& output() const { return out_; }
  /// Whether channel i's filter (mains, then helpers) gave an output on the last epoch: false
  /// at start-up and while it refills after a gap, whether or not the pipeline is ready.
  bool filter_warm(int i) const { return warm_[static_cast<std::size_t>(i)] != 0; }
  int filter_delay_samples() const { return delay_; }
  /// The strategy's calibration estimates (false: it makes none, or there is no strategy).
  bool calibration(CalibrationReport& out) {
    if (!strategy_ || !strategy_->report(out)) return false;
    out.k = last_k_;
    return true;
  }
  long last_k() const { return last_k_; }  // the epoch of the last step, -1 before the first
  void reset();

  // Operator actions and restored state (the service's commands and persisted isolations).
  /// Isolates main channel c as if the strategy had (it leaves the estimate and detection at
  /// once and is reported isolated); false when c is not a main or is isolated already.
  bool restore_isolation(int c);
  /// Releases main channel c (-1: every isolated channel, the helper too): its filter restarts
  /// and it joins the estimate once warm; the detection latch and the strategy's state go.
  /// Returns how many channels were released.
  int clear_isolation(int c);
  /// Hands the group to another strategy (null: detection only); isolations stay, the old
  /// strategy's disabled state and detection latch go.
  void replace_strategy(std::unique_ptr<IsolationStrategy> strategy);

 private:
  void rebuild();  // detector and estimator for the usable set (sec. 3.5)
  GroupModel group_;
  std::unique_ptr<IsolationStrategy> strategy_;
  long last_k_ = -1;
  bool estimable_ = false;  // the usable channels span 3 dimensions
  int n_;
  int delay_;
  std::vector<ChannelFilter> main_filters_;
  std::vector<ChannelFilter> helper_filters_;
  std::vector<double> main_f_;
  std::vector<double> helper_f_;
  std::vector<std::uint8_t> active_;   // not isolated
  std::vector<std::uint8_t> usable_;   // active and with a warm filter this epoch
  std::vector<std::uint8_t> built_;    // the usable set the detector/estimator were built for
  std::vector<std::uint8_t> warm_;     // per channel (mains, then helpers): filter output valid
  std::vector<std::uint8_t> restart_;  // per channel: filter must restart at the next sample
  bool helper_isolated_ = false;       // by a strategy that owns detection: it goes on without it
  bool disabled_by_helper_ = false;    // the strategy is disabled because the helper was isolated
  std::unique_ptr<GroupDetector> detector_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> estimator_;
  Eigen::Matrix3d normal_inv_ = Eigen::Matrix3d::Zero();  // (H_used^T H_used)^-1, with estimator_
  double noise_var_deg2_s2_ = -1.0;                       // the residual's variance per channel (< 0: none yet)
  void update_covariance(const Eigen::Vector3d& least_squares);
  PipelineOutput out_;
};

}  // namespace fdi
