# Noise-increase isolation: erratic (Gauss-Markov, 0.05 s) noise of the swept sigma added to sensor 2
# from 20 s of 60 s, on the thesis's trajectory (eq. 4.1); for fdi-montecarlo compare.
experiment:
  name: parity_glr_erratic_isolation
  group: ../groups/parity_glr.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: thesis_eq_4_1
  fault:
    type: erratic
    channel: 2
    onset_s: 20
    sigma_deg_s: [0.01, 3e-3, 1e-3, 3e-4]
