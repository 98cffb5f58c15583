# Stuck isolation: sensor 2 holds its last value from 20 s of 60 s, on the thesis's trajectory (eq. 4.1);
# for fdi-montecarlo compare.
experiment:
  name: parity_glr_stuck_isolation
  group: ../groups/parity_glr.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: thesis_eq_4_1
  fault:
    type: stuck
    channel: 2
    onset_s: 20
