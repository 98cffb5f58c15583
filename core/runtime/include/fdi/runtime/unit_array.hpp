#pragma once
// Fault detection and isolation on an array of 3-axis MEMS IMUs (docs/real-data.md),
// the core of the `imu_array` strategy. Beyond the thesis, which assumes white noise and exact
// timing: on real units the dominant errors are a time offset between units (1-4 samples in the
// quadrotor data, > 10 deg/s of disagreement under fast rotation), per-unit offsets of a few
// deg/s, and vibration that differs between units (2-10 deg/s rms sample to sample).
//
//   calibration (healthy data, the first calibration_s):
//     - each unit's time offset against the first unit: the fractional shift minimising the
//       disagreement of its body-frame rate with the reference's (grid search, then a parabola);
//     - each channel's bias relative to the array: the mean least-squares residual
//       (I - H H+) y of the time-aligned samples (the part common to all units is not
//       observable without a reference, and does not matter for consistency);
//     - the noise actually seen: each channel's residual sigma per sample, and for every test
//       window the spread of the integrated residual (pooled over the channels);
//     - each unit's relative scale and misalignment (least squares of the others' estimate on
//       its rate), reported; not applied (6 s fits did not reduce the residuals out of sample).
//   then, while healthy, the biases and noise follow slowly (tracking_s) and the time offsets are
//   re-estimated every retime_s; everything is frozen while a fault is detected.
//   detection: each channel's leave-one-unit-out residual r_c = y_c - h_c . w^(-unit of c), integrated
//     over windows of 0.25 ... 4 s: the angle (deg; for accelerometers the velocity, m/s) by which
//     the channel disagrees with the other
//     units over the window. Healthy disagreement comes in short transients (fast manoeuvres), so
//     its integral, not its mean, is what stays bounded: in the data it stays under ~3.7 deg for
//     every window from 0.5 to 2 s. A window fires when |integral| > max(integral_tolerance,
//     z * sigma_window), z from the false-alarm budget (Gaussian, Bonferroni over channels and
//     windows): the estimated covariance raises the threshold when the vibration seen is larger.
//   noise: a channel whose residual changes (sample to sample) carry more than noise_ratio times
//     their own healthy power over noise_window_s fires too (the changes, not the residual: a step
//     or a ramp, which also spills into the other units' residuals, hardly moves them).
//   isolation: the channel with the largest score (integral / threshold) when it beats every
//     channel outside its unit by `margin`, for confirm_s; a unit is isolated whole when another
//     of its axes also fires, or at once when all its axes stop changing (stuck_epochs identical
//     raw outputs: a frozen or dead unit).
//   recovery: least squares on the calibrated (time-aligned, bias-corrected) healthy channels.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fdi/model/calibration.hpp"
#include "fdi/model/fault_estimate.hpp"
#include "fdi/model/geometry.hpp"

namespace fdi {

struct ArraySettings {
  double calibration_s = 6.0;           // healthy data before the first test
  double max_time_offset_s = 0.25;      // searched +- around the reference unit
  double tracking_s = 30.0;             // bias and noise tracking time constant while healthy
  double retime_s = 10.0;               // time offsets re-estimated over this much healthy data
  std::vector<double> windows_s = {0.25, 0.5, 1.0, 2.0, 4.0};
  /// The values' unit, as SensorSpec::unit: "deg_s" (gyros) or "m_s2" (accelerometers). Only
  /// names change with it (the report's entries); the method is the same in either unit.
  std::string unit = "deg_s";
  /// Integrated disagreement below which nothing fires, in the unit x s: deg for gyros (the
  /// strategy's angle_tolerance_deg), m/s for accelerometers (velocity_tolerance_m_s).
  double integral_tolerance = 6.0;
  double false_alarms_per_hour = 0.01;  // budget for the noise-scaled part of the threshold
  double confirm_s = 0.05;              // the same clear culprit for this long
  double margin = 1.5;                  // its score / the best score outside its unit
  int stuck_epochs = 8;                 // identical raw outputs on every axis: a frozen unit
  double noise_window_s = 1.0;          // residual power compared over this window
  double noise_ratio = 25.0;            // a channel's residual power / the median channel's: noise added
  double release_s = 2.0;               // no isolation and quiet this long: the alarm is over
};

struct ArrayDecision {
  bool calibrated = false;
  bool fault_detected = false;
  double statistic = 0.0;   // best score (integrated residual / its threshold); fires above 1
  double threshold = 1.0;
  int accused = -1;
  unsigned confirmations = 0;
  double confidence = 0.0;
  int isolated = -1;               // committed this epoch (lowest channel of the mask)
  std::uint64_t isolated_mask = 0; // every channel committed this epoch
  FaultEstimate fault;
  bool has_estimate = false;
  Eigen::Vector3d estimate_deg_s = Eigen::Vector3d::Zero();  // at the aligned epoch
};

class UnitArrayMonitor {
 public:
  /// h: n x 3 channel axes (body frame); channel_unit: per channel its unit or -1 (a single-axis
  /// sensor, its own group). Throws std::invalid_argument on settings that cannot work.
  UnitArrayMonitor(const MatrixX3& h, std::vector<int> channel_unit, double rate_hz, ArraySettings settings);

  /// One epoch: raw values of every channel, active[c] = 0 when the channel has no sample now
  /// or is isolated (the monitor keeps its own isolations; a channel it did not isolate that is
  /// inactive has simply no sample this epoch).
  const ArrayDecision& step(long k, const double* raw, const std::uint8_t* active);
  void reset();

  CalibrationState state() const;
  /// Every estimate with its uncertainty (time offsets, biases, noise, thresholds, scale and
  /// misalignment), appended to `out`.
  void report(std::vector<CalibrationEntry>& out) const;
  int channels() const { return n_; }
  const ArraySettings& settings() const { return s_; }

 private:
  using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;  // products with it allocate nothing
  struct Estimators {
    Matrix3X all;                        // 3 x n: least squares over the available channels
    bool all_ok = false;                 // they span 3 dimensions
    std::vector<Matrix3X> others;        // per group: 3 x n, without that group's channels
    std::vector<std::uint8_t> can;       // per group: the others span 3 dimensions
  };
  using History = std::vector<std::vector<double>>;  // per channel, in time order
  static constexpr std::size_t kMaxWindows = 16;       // windows pooled per epoch

  // unit_array.cpp: construction, reset, the epoch's order of work, the report
  const Estimators& estimators(std::uint64_t mask);  // cached per set of available channels
  Estimators make_estimators(std::uint64_t mask) const;
  void begin_epoch();
  void store_samples(const double* raw, const std::uint8_t* active);
  void reset_statistics();

  // unit_array_alignment.cpp: the time offsets between units, samples at the aligned epoch
  double aligned(int c) const;
  /// The calibrated samples at the aligned epoch into y_; the mask of the channels that have one.
  std::uint64_t aligned_samples();
  void estimate_offsets(const History& x, long count, bool refine_only);
  /// Epoch t of a stored history, every channel time-aligned (and debiased): false if one is missing.
  bool aligned_at(const History& x, long t, bool debias, Eigen::VectorXd& m) const;

  // unit_array_calibration.cpp: biases, noise, thresholds, scale; their tracking while healthy
  void finish_calibration(long k);
  History lsq_residuals(const History& x, long count, const Estimators& est, long margin) const;
  History loo_residuals(const History& x, long count, const Estimators& est, long margin) const;
  void calibrate_biases(const History& e_hist, long samples);
  void calibrate_noise(const History& r_hist, long samples);
  void calibrate_windows(const History& r_hist);
  void estimate_scale(const History& x, long count);
  void estimate_unit_scale(const History& x, long count, int g, std::size_t slot, long margin);
  void track_noise(std::uint64_t mask, const Eigen::Vector3d& w, double gain);
  void track_windows(const double* pooled, std::size_t nw, std::uint64_t mask, double gain);
  void retime_if_due();

  // unit_array_residuals.cpp: leave-one-unit-out residuals and the detection statistics
  Eigen::Vector3d recover(const Estimators& est);
  void residuals(const Estimators& est, std::uint64_t mask);
  void integrate_residuals(double* pooled, std::size_t nw);
  void score_noise();

  // unit_array_isolation.cpp: the culprit, its confirmation, frozen units, the commit
  bool isolate_frozen_unit(long k);
  int best_channel(double& best, double& second) const;
  void update_alarm(bool fired, double best);
  int accuse(long k, int acc, std::size_t nw);
  void estimate_fault(long k, int acc, std::size_t nw);
  void commit(long k, int acc);
  void isolate(std::uint64_t mask, long k, FaultClass kind);

  // configuration
  MatrixX3 h_;
  std::vector<int> group_;        // per channel: its isolation group (unit, or itself)
  std::vector<int> group_unit_;   // per group: the unit index, or -1
  std::vector<std::vector<int>> members_;  // per group: its channels
  int n_ = 0, groups_ = 0;
  double rate_hz_ = 0.0, dt_s_ = 0.0;
  ArraySettings s_;
  long calib_n_ = 0, retime_n_ = 0, confirm_n_ = 0, release_n_ = 0;
  int max_back_ = 0;              // ring length - 2
  std::vector<int> window_n_;
  double z_ = 0.0;
  // state
  long epochs_ = 0;
  bool calibrated_ = false;
  bool in_fault_ = false;
  long quiet_ = 0;
  std::vector<std::uint8_t> isolated_;          // per channel
  std::vector<std::vector<double>> ring_;       // per channel: raw values (NaN = none), newest at head_
  int head_ = 0, ring_len_ = 0;
  std::vector<std::vector<double>> hist_;       // per channel: healthy history for (re)calibration
  long hist_count_ = 0;
  std::vector<double> offset_;      // per group: time offset in samples (vs the reference unit)
  std::vector<double> offset_sigma_;
  std::vector<double> back_;        // per group: offset - min offset (>= 0): samples back in the ring
  double delay_ = 0.0;              // samples the aligned epoch lags the newest
  std::vector<double> bias_, bias_var_;  // per channel, relative to the array
  std::vector<double> noise_var_;        // per channel: residual variance per sample
  std::vector<double> diff_var_;         // per channel: variance of its sample-to-sample change
  long noise_n_ = 0;
  std::vector<double> window_var_;       // per window: pooled variance of the integrated residual (deg^2)
  std::vector<double> thresholds_deg_;   // per window
  std::vector<double> scale_, scale_sigma_, misalign_, misalign_sigma_;  // per unit x axis / per unit
  std::vector<double> last_raw_;
  std::vector<long> repeats_;
  std::vector<std::vector<double>> cum_;  // per channel: ring of the integrated residual (deg)
  int cum_head_ = 0, cum_len_ = 0;
  long cum_count_ = 0;
  std::vector<double> integral_;          // per channel (deg)
  std::vector<std::vector<double>> sq_;   // per channel: ring of squared residuals (noise window)
  std::vector<double> sq_sum_;            // per channel: their sum
  std::vector<double> last_r_;            // per channel: the previous epoch's residual
  int sq_head_ = 0, noise_n_window_ = 1;
  long sq_count_ = 0;
  std::vector<double> y_, r_, score_;
  std::map<std::uint64_t, Estimators> cache_;
  std::uint64_t last_mask_ = 0;         // the last lookup (the mask seldom changes)
  const Estimators* last_est_ = nullptr;
  long since_retime_ = 0;
  int accused_ = -1;
  long confirm_count_ = 0;
  ArrayDecision out_;
};

}  // namespace fdi
