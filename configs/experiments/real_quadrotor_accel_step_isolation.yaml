# Step isolation on the accelerometers of real flights (issue 21 item 6): a bias step in m/s^2
# injected into one axis of one unit (drawn per run) of the recorded specific force, onset uniform
# from 7 s after the start to 4 s before the end (1 s after the group's calibration_s, 6 s in
# ../groups/quadrotor_mimu_accel.yaml: keep the two consistent). Run r of a recording gets the same
# unit, axis and onset for every magnitude (common random numbers), and the same as in the gyros'
# real_quadrotor_step_isolation.yaml.
experiment:
  name: real_quadrotor_accel_step_isolation
  group: ../groups/quadrotor_mimu_accel.yaml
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
    magnitude_m_s2: [5, 3, 2, 1.5, 1, 0.7, 0.5, 0.4, 0.3]   # the whole curve, down to where it fails
