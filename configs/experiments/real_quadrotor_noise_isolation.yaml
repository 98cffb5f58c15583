# Added noise on real flights (issue 14): broadband noise (fault type erratic: first-order
# Gauss-Markov, 50 ms correlation time) of standard deviation sigma_deg_s added to one axis of
# one unit (drawn per run), on top of the 2-10 deg/s rms vibration the units already differ by.
experiment:
  name: real_quadrotor_noise_isolation
  group: ../groups/quadrotor_mimu.yaml
  protocol: isolation
  seed: 1
  runs_per_recording: 40
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
  fault:
    type: erratic
    target: axis
    unit: random
    axis: random
    onset_window_s: [7, 4]
    correlation_time_s: 0.05
    sigma_deg_s: [40, 20, 10, 5]
