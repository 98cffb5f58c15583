#pragma once
// A recording replayed with every unit on its own clock (issue 21, item 1: the proof on real
// data). Each unit of the recording gets, per run, its own rate, phase, clock drift, stamp
// jitter, FIFO bursts, drops, late deliveries and bad samples; its samples are the recording
// interpolated at the unit's own instants, stamped with the true time plus jitter, delivered in
// the order they arrive, and resampled onto the group's grid by a UnitRetimer
// (fdi/runtime/unit_retimer.hpp), as the service would. The result is a Recording on the grid
// again, which run_recording_trial replays unchanged (faults are injected on the grid epochs, as
// before). Pure: everything is drawn from the seed (deterministic per seed, whatever the thread).
//
// What is drawn, per unit and run:
//   rate       from `rates_hz` (uniform over the set) or, when that is empty, log-uniform in
//              [rate_min_hz, rate_max_hz] (as many units below the geometric mean as above);
//   phase      uniform in one of the unit's periods: its first sample instant after the start;
//   drift      uniform in +-drift_ppm: the unit's clock runs fast by that much, its samples are
//              1 / (rate (1 + drift)) apart in true time (stamps are true time: a driver's
//              host-clock stamps; see docs/real-data.md "Units on their own clocks");
//   burst      N uniform in [burst_min, burst_max]: the unit's samples arrive N at a time, when
//              the last of the N was taken plus delivery_ms (stamps unaffected).
// and per sample: jitter uniform in +-jitter_ms added to its stamp; dropped with
// drop_probability (never taken); delivered late_ms after its burst with late_probability
// (after later samples: the retimer then finds its stamp behind); followed by a bad sample with
// bad_sample_probability (a stamp repeating this one, going back by up to 50 ms, or 1-100 s
// in the future, or a NaN or infinite value; its values are nonsense, up to +-1000 deg/s).
#include <cstdint>
#include <vector>

#include "fdi/runtime/unit_retimer.hpp"
#include "fdi/simulation/recording.hpp"
#include "fdi/simulation/rng.hpp"

namespace fdi {

struct RetimeSpec {
  std::vector<double> rates_hz;      // a set to draw each unit's rate from; empty: the range below
  double rate_min_hz = 100.0;        // log-uniform range of the unit rates [Hz]
  double rate_max_hz = 2000.0;
  double drift_ppm = 200.0;          // clock drift uniform in +- this [ppm]
  double jitter_ms = 1.0;            // stamp jitter uniform in +- this, per sample [ms]
  int burst_min = 1;                 // FIFO burst size N, uniform in [burst_min, burst_max] per unit
  int burst_max = 16;
  double delivery_ms = 2.0;          // from a burst's last sample to its arrival [ms]
  double drop_probability = 0.001;   // a sample is lost
  double late_probability = 0.001;   // a sample arrives late_ms after its burst
  double late_ms = 20.0;             // [ms]
  double bad_sample_probability = 0.0005;  // a bad sample follows a sample
  double max_gap_ms = 50.0;          // the retimer's max_gap_ns [ms]
  double future_tolerance_ms = 100.0;  // the retimer's future_tolerance_ns [ms]
};

/// Throws ModelError naming the field when a value is out of its range.
void validate_retime_spec(const RetimeSpec& s);

/// One unit's clock in one run.
struct UnitClock {
  double rate_hz = 0.0;
  double phase_s = 0.0;   // first sample instant after the recording's first epoch
  double drift_ppm = 0.0;
  int burst = 1;
};

/// What the re-timing of one unit did in one run.
struct UnitRetimeReport {
  UnitClock clock;
  long samples = 0;           // samples the unit took (delivered, good ones)
  long dropped = 0;           // samples lost (drop_probability)
  long not_recorded = 0;      // instants where the recording has no row (its own drops or bad rows): no sample
  long late = 0;              // samples delivered late_ms after their burst
  long bad_injected = 0;      // bad samples added
  RetimerCounters retimer;    // what the unit's retimer accepted and rejected
  long absent_epochs = 0;     // grid epochs of the recording this unit has no value for
  /// What the re-timing changed: the sum of (re-timed - recorded)^2 over the axes of the epochs
  /// both have [(deg/s)^2], and how many values that is (interpolation, jitter and drift together).
  double change_sq_sum = 0.0;
  long change_n = 0;
};

struct RetimeReport {
  std::vector<UnitRetimeReport> units;
};

/// Draws the units' clocks of one run (what retime_recording uses with the same seed).
std::vector<UnitClock> draw_unit_clocks(const RetimeSpec& spec, int units, std::uint64_t seed);

/// One sample of a unit on its own clock as a driver delivers it: its stamp and arrival on the
/// common time base [ns], its three axes.
struct StampedUnitSample {
  std::int64_t stamp_ns;
  std::int64_t arrival_ns;
  double v[3];
};
/// Unit u of `rec` on clock `clk`, as its driver delivers it: every sample (bad ones included),
/// in arrival order, stamped on a base where the recording's epoch 0 is t0_ns (drops, jitter,
/// bursts, late and bad samples drawn from `seed` as retime_recording does; what was drawn goes
/// into *report when given: samples, dropped, not_recorded, late, bad_injected). What
/// retime_recording feeds the unit's retimer, and what fdi-sim publishes as a ROS 2 IMU driver.
std::vector<StampedUnitSample> unit_samples(const Recording& rec, int u, double grid_rate_hz, const UnitClock& clk,
                                            const RetimeSpec& spec, std::uint64_t seed, std::int64_t t0_ns,
                                            UnitRetimeReport* report = nullptr);
/// `rec` with each unit re-timed as above, on the grid of `grid_rate_hz` (the group's rate):
/// epoch k of the result is the instant of epoch k of `rec`. Its `report` holds the recording's
/// load report unchanged. Throws ModelError on a bad spec or rate.
Recording retime_recording(const Recording& rec, double grid_rate_hz, const RetimeSpec& spec, std::uint64_t seed,
                           RetimeReport* report = nullptr);

/// Seed of the re-timing of a run with seed run_seed (a stream of its own: the fault's draws do
/// not move when re-timing is switched on).
inline std::uint64_t retime_seed(std::uint64_t run_seed) { return derive_seed(run_seed, 0x2E71AEULL); }

}  // namespace fdi
