# What a rate fault costs the attitude on the real quadrotor flights (issue 14):
#   fdi-montecarlo attitude configs/studies/attitude_cost.yaml --out-dir docs/results --figures-dir docs/figures
# Each run replays one flight with a bias step on one unit axis and integrates the attitude from
# the onset with (a) the faulty unit alone, (b) the plain mean of the four units, (c) the
# service's recovered rate, (d) the bias-corrected mean with the faulty unit dropped d s after
# the onset; each against the same estimator on the fault-free values (results:
# docs/results/attitude_cost.md). The figure of one replayed flight, with this file's group and
# format (docs/figures/real_flight_step.png):
#   fdi-montecarlo attitude configs/studies/attitude_cost.yaml --figure data/quadrotor-mimu/horizontal/path_9 \
#     --unit 2 --axis y --magnitude 10 --onset 20 --out-dir docs/figures
attitude_study:
  name: attitude_cost                        # the output files' names: attitude_cost.md, ...
  group: ../groups/quadrotor_mimu.yaml       # imu_array; its calibration gives the biases of (d)
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*   # the 27 flights, 18 to 55 s each
  seed: 1
  runs_per_recording: 4                      # unit, axis and onset drawn per run, the same at every magnitude
  fault:                                     # as a real-data experiment's fault entry
    type: step                               # the study's cost grows as magnitude x time: a step
    target: axis
    unit: random
    axis: random
    # onset uniform from 8 s after the start (2 s after the group's calibration_s: 6) to 10.5 s
    # before the end: the horizon (10 s) and a sample after every onset; the shortest flight
    # (path_12, 18.5 s) then has its onset at 8 s
    onset_window_s: [8, 10.5]
    magnitude_deg_s: [2, 5, 10, 20]
  horizon_s: 10                              # the error is taken over [onset, onset + horizon]
  report_times_s: [1, 5]                     # the tables' columns, with the horizon
  isolation_delays_s: [0.1, 0.25, 0.5, 1, 2, 5]   # (d): the faulty unit dropped d s after the onset
  plot_magnitude_deg_s: 10                   # the error-vs-time plot's magnitude
