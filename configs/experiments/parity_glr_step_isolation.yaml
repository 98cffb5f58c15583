# Step isolation (protocol SI) with the noise-weighted parity strategy: 60 s runs, a step in
# sensor 1 at 20 s, w = 0 (configs/groups/parity_glr.yaml). Same protocol and seeds as
# aux_sensor_step_isolation.yaml, for a side-by-side comparison.
experiment:
  name: parity_glr_step_isolation
  group: ../groups/parity_glr.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [0.0075, 0.001, 2.8e-4, 1e-4, 5e-5]
