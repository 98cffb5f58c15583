attitude_study:
  name: attitude_cost
  group: ../groups/quadrotor_mimu.yaml
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
  seed: 1
  runs_per_recording: 4
  fault:
    type: step
    target: axis
    unit: random
    axis: random
    onset_window_s: [8, 10.5]
    magnitude_deg_s: [2, 5, 10, 20]
  horizon_s: 10
  report_times_s: [1, 5]
  isolation_delays_s: [0.1, 0.25, 0.5, 1, 2, 5]
  plot_magnitude_deg_s: 10
