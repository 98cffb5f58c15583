# Spike isolation: 5 impulses of the swept size in sensor 2, 0.2 s apart, from 20 s of 60 s, on the
# thesis's trajectory (eq. 4.1); for fdi-montecarlo compare.
experiment:
  name: aux_sensor_spike_isolation
  group: ../groups/aux_sensor.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: thesis_eq_4_1
  fault:
    type: spike
    channel: 2
    onset_s: 20
    spike_count: 5
    spike_interval_s: 0.2
    magnitude_deg_s: [0.1, 0.03, 0.01, 3e-3]
