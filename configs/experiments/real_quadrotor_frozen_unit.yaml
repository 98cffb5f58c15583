# A frozen unit on real flights (issue 14): all three axes of one unit (drawn per run) hold their
# last output from the onset on (fault type stuck, target unit), as a hung sensor or a stalled
# link repeating its last sample would. Correct: the unit's three channels committed at once.
# Onset window as in real_quadrotor_step_isolation.yaml (calibration_s + 1 s, 4 s margin).
experiment:
  name: real_quadrotor_frozen_unit
  group: ../groups/quadrotor_mimu.yaml
  protocol: isolation
  seed: 1
  runs_per_recording: 40
  recording_format: ../recordings/quadrotor_mimu_paths.yaml
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
  fault:
    type: stuck
    target: unit
    unit: random
    onset_window_s: [7, 4]
