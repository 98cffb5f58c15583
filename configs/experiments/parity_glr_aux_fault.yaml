# Helper health: a step in the aux sensor itself (channel 5 = the helper of
# configs/groups/parity_glr.yaml) at 20 s of 60 s, w = 0. Correct = the aux reported faulty
# and no main isolated until the end of the run; wrong = any main isolated (issue 5 target:
# a 0.01 deg/s aux step reported in >= 99 % of runs with zero mains isolated).
experiment:
  name: parity_glr_aux_fault
  group: ../groups/parity_glr.yaml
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
