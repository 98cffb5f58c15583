# Ramp isolation with the thesis's aux rule, on the seeds and ramps of parity_glr_ramp_isolation.yaml
# (120 s runs, a ramp in sensor 1 from 20 s, w = 0): a side-by-side comparison (fdi-montecarlo compare).
experiment:
  name: aux_sensor_ramp_isolation
  group: ../groups/aux_sensor.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 120
  trajectory: zero
  fault:
    type: ramp
    channel: 1
    onset_s: 20
    slope_deg_s2: [1e-3, 5e-4, 3e-4, 2e-4, 1e-4, 5e-5]
