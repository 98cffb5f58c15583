# Step isolation on real flights (issue 14): a bias step injected into one axis of one unit
# (drawn per run) of the recorded quadrotor data, onset uniform from 7 s after the start to 4 s
# before the end. The onset window starts 1 s after the group's calibration_s (6 s in
# ../groups/quadrotor_mimu.yaml): keep the two consistent if that changes. Run r of a recording
# gets the same unit, axis and onset for every magnitude (common random numbers).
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
    magnitude_deg_s: [20, 15, 10, 7, 5, 3, 2, 1.5, 1]   # the whole curve, down to where it fails
