experiment:
  name: real_quadrotor_step_isolation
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
    magnitude_deg_s: [20, 15, 10, 7, 5, 3, 2, 1.5, 1]
