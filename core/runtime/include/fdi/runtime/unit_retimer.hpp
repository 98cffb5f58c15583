#pragma once
// Resamples one unit's timestamped samples onto its group's epoch grid (issue 21, item 1).
// Pure: stamps and arrival times are passed in; nothing here reads a clock.
//
// Real IMUs each run on their own oscillator: their own rate (100 Hz .. 2 kHz), phase and drift;
// drivers read FIFOs in bursts and stamp each sample with a time. No driver knows another's
// sample index. A UnitRetimer takes ONE unit's samples with their stamps and gives the group's
// epochs it can now interpolate, so that every unit of a group reaches the strategies on one
// grid whatever its own clock.
//
// The grid. Epoch k is the instant k * period_ns of the common time base (the grid is anchored
// at t = 0, not at a first sample), so every unit and every service instance agrees on which
// instant epoch k is without coordination. period_ns is an integer: at 120 Hz it is 8 333 333 ns
// (the grid then runs at 120.000005 Hz, 40 ppb off: what matters is that everyone uses the same
// integer, fdi::grid_period_ns(rate_hz)).
//
// The value of epoch k is the linear interpolation between the two accepted samples that bracket
// t_k = k * period_ns (s0 < t_k <= s1): v = v0 + (v1 - v0) (t_k - s0) / (s1 - s0); a sample
// exactly at t_k gives its own value. Epochs are produced in increasing order, each once.
//   - A unit faster than the grid (1 kHz into 120 Hz) produces an epoch on about every
//     rate/grid-th sample, interpolated between the two samples around it (the samples between
//     two epochs are not used: no averaging, see docs/real-data.md "Units on their own clocks"
//     for what this costs on real vibration).
//   - A unit slower than the grid (100 Hz into 200 Hz) produces several epochs on one sample,
//     all between the same two samples.
//   - Bursts (a FIFO delivering many samples at once) change nothing: only stamps matter, the
//     arrival time is used for the future check only.
//   - A gap between two accepted samples longer than max_gap_ns is not interpolated: the epochs
//     inside it are not produced (the unit is absent there, as a dropout) and counted in
//     gap_epochs. The first sample produces only an epoch exactly at its stamp.
//
// Bad samples (rejected with the verdict the caller counts; a rejected sample changes nothing:
// neither the last sample, nor the epochs produced, nor anything but its own counter):
//   nan / inf       a value is NaN / +-Inf                         (SampleVerdict::nan / inf)
//   duplicate       the stamp repeats the last accepted one        (SampleVerdict::duplicate)
//   out_of_order    the stamp is before the last accepted one, or more than
//                   future_tolerance_ns ahead of arrival_ns        (SampleVerdict::out_of_order)
// These are the shared reject categories (fdi/model/reject_categories.hpp), with the meaning
// they have there for epochs (already received / already processed or implausibly far ahead),
// so the service's counters, metrics and wire RejectCounts need no new field. Which of the two
// out_of_order cases it was is kept apart in RetimerCounters (backward, future). Saturation
// (out_of_range) is not judged here: the epoch aligner / group monitor downstream judges the
// values it is given, as for any sample.
//
// Latency. Epoch k is produced when the unit's first sample stamped at or after t_k arrives.
// That sample is taken at most one unit sample period P_u after t_k (plus the stamp jitter J),
// and arrives after the unit's delivery delay D (transport, and the wait for its FIFO burst:
// (N - 1) P_u for bursts of N). So the retiming adds at most P_u + J + D to an epoch's latency
// (on a 100 Hz unit with 1 ms jitter delivered 2 ms after sampling, one at a time: 13 ms;
// 2 kHz: 3.5 ms). Across a gap no epoch waits: the ones inside it are simply not produced.
//
// A unit's time offset. The grid puts each sample where its stamp says. A constant error of the
// stamps (the unit's filter group delay, a driver stamping at read rather than at sampling, a
// clock offset) is therefore still in the resampled values as a time shift of that unit. It is
// what the imu_array strategy's time-offset calibration (UnitArrayMonitor, unit_array_alignment)
// measures and removes on the grid: each unit's fractional shift against the first unit within
// +-max_time_offset_s (0.25 s), estimated on the first calibration_s and re-estimated every
// retime_s of healthy data (within +-2 samples, moved halfway, so a drift of the offset of up to
// about one sample per retime_s is followed). The retimer removes what the stamps know; the
// calibration refines what remains.
//
// Stamps that jump back for good (a unit restarting its clock) are rejected until they pass the
// last accepted stamp; a caller that knows of a restart calls reset().
#include <cstdint>
#include <vector>

#include "fdi/runtime/epoch_aligner.hpp"  // SampleVerdict

namespace fdi {

struct RetimerConfig {
  std::int64_t period_ns = 0;                      // the group's epoch period [ns]; epoch k is at k * period_ns
  std::int64_t max_gap_ns = 50'000'000;            // no interpolation across a longer gap between samples [ns]
  std::int64_t future_tolerance_ns = 100'000'000;  // a stamp further ahead of its arrival is bad [ns]
};

/// The grid period of a group at rate_hz: llround(1e9 / rate_hz) ns (>= 1). Throws ModelError
/// when rate_hz is not positive and finite.
std::int64_t grid_period_ns(double rate_hz);

/// What one retimer has seen since construction (or reset()).
struct RetimerCounters {
  long accepted = 0;    // samples taken
  long nan = 0;         // rejected: a value is NaN
  long inf = 0;         // rejected: a value is +-Inf
  long repeated = 0;    // rejected (duplicate): the stamp repeats the last accepted one
  long backward = 0;    // rejected (out_of_order): the stamp is before the last accepted one
  long future = 0;      // rejected (out_of_order): the stamp lies more than future_tolerance_ns ahead of arrival
  long epochs = 0;      // epochs produced
  long gap_epochs = 0;  // epochs not produced, inside gaps longer than max_gap_ns
  long rejected() const { return nan + inf + repeated + backward + future; }
};

class UnitRetimer {
 public:
  /// channels: values per sample (3 for a 3-axis unit). Throws ModelError when channels < 1,
  /// period_ns < 1, max_gap_ns < 1, future_tolerance_ns < 0, or max_gap_ns / period_ns > 1e6
  /// (that ratio bounds the epochs one push can produce; their storage is reserved here).
  UnitRetimer(int channels, RetimerConfig config);

  /// Takes one sample of the unit: stamp_ns on the common time base, `values` (channels() of
  /// them), arrival_ns the receiver's clock (same base). Returns accepted, or the reject
  /// verdict (see above; the state is then unchanged). The epochs this sample completes are
  /// then available through produced() / epoch() / values(), until the next push.
  SampleVerdict push(std::int64_t stamp_ns, const double* values, std::int64_t arrival_ns);

  /// Epochs completed by the last push, in increasing order (0 after a rejected push).
  int produced() const { return produced_; }
  /// The i-th of them (0 <= i < produced()): its epoch index and its channels() values.
  std::int64_t epoch(int i) const { return out_epochs_[static_cast<std::size_t>(i)]; }
  const double* values(int i) const { return out_values_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(channels_); }

  /// Forgets the last sample (the next one starts afresh, as the first); counters are kept.
  void reset();

  int channels() const { return channels_; }
  const RetimerConfig& config() const { return cfg_; }
  const RetimerCounters& counters() const { return counters_; }
  bool started() const { return started_; }
  /// The last accepted stamp (meaningful when started()).
  std::int64_t last_stamp_ns() const { return last_stamp_ns_; }
  /// The next epoch a push can produce (meaningful when started()): every epoch before it was
  /// produced or skipped.
  std::int64_t next_epoch() const { return next_epoch_; }
  /// The instant of epoch k [ns].
  std::int64_t epoch_time_ns(std::int64_t k) const { return k * cfg_.period_ns; }
  /// The last epoch at or before t_ns: floor(t_ns / period_ns), also for negative t_ns.
  std::int64_t epoch_at_or_before(std::int64_t t_ns) const;

 private:
  void emit(std::int64_t k, const double* v);

  int channels_;
  RetimerConfig cfg_;
  RetimerCounters counters_;
  bool started_ = false;       // a last sample to interpolate from
  bool ever_started_ = false;  // next_epoch_ is set
  std::int64_t last_stamp_ns_ = 0;
  std::int64_t next_epoch_ = 0;
  std::vector<double> last_values_;
  int produced_ = 0;
  std::vector<std::int64_t> out_epochs_;
  std::vector<double> out_values_;
};

}  // namespace fdi
