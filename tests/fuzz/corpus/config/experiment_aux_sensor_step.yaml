experiment:
  name: aux_sensor_step_isolation
  group: ../groups/aux_sensor.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [0.05, 0.025, 0.01, 0.0075, 0.005, 0.004, 0.003, 0.0025]
