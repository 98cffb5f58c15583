# Spikes on real flights (issue 14): spike_count single-sample impulses of magnitude_deg_s,
# spike_interval_s apart, in one axis of one unit (drawn per run). A lone spike moves the
# integrated disagreement by magnitude / 120 Hz deg only: whether it should be isolated at all
# is what the wrong and missed columns tell.
experiment:
  name: real_quadrotor_spike_isolation
  group: ../groups/quadrotor_mimu.yaml
  protocol: isolation
  seed: 1
  runs_per_recording: 40
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
  fault:
    type: spike
    target: axis
    unit: random
    axis: random
    onset_window_s: [7, 4]
    spike_count: 10
    spike_interval_s: 0.1
    magnitude_deg_s: [1000, 500, 200, 100]
