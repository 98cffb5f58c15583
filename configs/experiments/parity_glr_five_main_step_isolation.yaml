# Step isolation (SI: 60 s, a step in sensor 1 at 20 s, w = 0) with the noise-weighted parity strategy on
# five mains (configs/groups/parity_glr_five_main.yaml); compare five_principal_step_isolation.yaml.
experiment:
  name: parity_glr_five_main_step_isolation
  group: ../groups/parity_glr_five_main.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [2.8e-4, 1e-4, 4e-5, 2e-5, 1e-5, 5e-6]
