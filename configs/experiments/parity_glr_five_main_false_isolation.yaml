# Healthy 600 s runs with the noise-weighted parity strategy (group parity_glr_five_main.yaml): a step of 1e-12 deg/s (nothing)
# at 599.9 s, so any isolation is a false one (counted as "wrong"). 300 runs, seed 1.
experiment:
  name: parity_glr_five_main_false_isolation
  group: ../groups/parity_glr_five_main.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 600
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 599.9
    magnitude_deg_s: 1.0e-12
