# Ramp isolation on real flights (issue 14): a bias growing at slope_deg_s2 in one axis of one
# unit (drawn per run). Onset window as in real_quadrotor_step_isolation.yaml (calibration_s + 1
# s after the start, 4 s before the end: the slowest ramp reaches 2 deg/s in those 4 s).
experiment:
  name: real_quadrotor_ramp_isolation
  group: ../groups/quadrotor_mimu.yaml
  protocol: isolation
  seed: 1
  runs_per_recording: 40
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
  fault:
    type: ramp
    target: axis
    unit: random
    axis: random
    onset_window_s: [7, 4]
    slope_deg_s2: [20, 10, 5, 2, 1, 0.5]
