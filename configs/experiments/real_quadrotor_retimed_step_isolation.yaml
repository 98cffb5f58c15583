# As real_quadrotor_step_isolation.yaml (issue 14), with every unit of every run on its own clock
# (issue 21, item 1): per run and unit a rate (log-uniform 100 Hz .. 2 kHz), a phase, a clock drift, FIFO
# bursts; per sample stamp jitter, drops, late deliveries and bad samples. Each unit's samples are
# the recording interpolated at that unit's own instants, stamped with the true time + jitter,
# and resampled onto the group's 120 Hz grid by a UnitRetimer before the pipeline, as the service
# does (core/simulation/retimed_recording.hpp; docs/real-data.md, "Units on their own clocks").
# Faults are injected on the grid epochs, as in the original. Issue 14's targets, unchanged.
experiment:
  name: real_quadrotor_retimed_step_isolation
  group: ../groups/quadrotor_mimu.yaml
  protocol: isolation
  seed: 1
  runs_per_recording: 40
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
  fault:
    type: step
    target: axis
    unit: random
    axis: random
    onset_window_s: [7, 4]
    magnitude_deg_s: [20, 15, 10, 7, 5, 3, 2, 1.5, 1]   # the whole curve, down to where it fails
  retime:                      # every key optional; these are the defaults
    rate_hz: [100, 2000]       # each unit's rate, log-uniform in [min, max] (or rates_hz: [a set])
    drift_ppm: 200             # clock drift, uniform in +-
    jitter_ms: 1               # stamp jitter, uniform in +-, per sample
    burst_samples: [1, 16]     # FIFO burst size N per unit, uniform
    delivery_ms: 2             # a burst arrives this long after its last sample
    drop_probability: 0.001    # a sample lost
    late_probability: 0.001    # a sample delivered late_ms after its burst (after later ones)
    late_ms: 20
    bad_sample_probability: 0.0005  # a bad sample (repeated/backward/future stamp, NaN, Inf) follows a sample
    max_gap_ms: 50             # the retimer does not interpolate across a longer gap
    future_tolerance_ms: 100   # a stamp further ahead of its arrival is a bad sample
