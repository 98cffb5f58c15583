# Dropouts on real flights (issue 14): one unit (drawn per run) delivers no samples for
# duration_s (the pipeline's present flags are 0), then resumes. A missing unit is not a faulty
# one: here "missed" (nothing committed) is the wanted outcome, "wrong" counts healthy units
# blamed, and "correct" a strategy that gave up on the silent unit.
experiment:
  name: real_quadrotor_dropout
  group: ../groups/quadrotor_mimu.yaml
  protocol: isolation
  seed: 1
  runs_per_recording: 40
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
  fault:
    type: dropout
    target: unit
    unit: random
    onset_window_s: [7, 4]
    duration_s: [0.05, 0.5, 2]
