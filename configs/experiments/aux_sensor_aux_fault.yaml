# Helper health with the thesis's aux rule, for comparison with parity_glr_aux_fault.yaml
# (same seeds): a step in the aux sensor itself (channel 5) at 20 s of 60 s, w = 0. The
# thesis's strategy runs only after detection on the mains, so it never sees an aux fault.
experiment:
  name: aux_sensor_aux_fault
  group: ../groups/aux_sensor.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 5
    onset_s: 20
    magnitude_deg_s: [0.01, 0.003, 0.001, 3e-4]
