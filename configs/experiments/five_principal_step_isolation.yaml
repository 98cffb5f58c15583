# Step isolation (protocol SI): 60 s runs, a step in sensor 1 at 20 s, w = 0, the group's
# own isolation settings (configs/groups/five_principal.yaml). Correct/wrong isolation rates with 95 %
# Clopper-Pearson intervals; delays over correct isolations.
experiment:
  name: five_principal_step_isolation
  group: ../groups/five_principal.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [0.001, 0.0005, 0.0003, 0.00028, 0.00025, 0.00023, 0.0002]
