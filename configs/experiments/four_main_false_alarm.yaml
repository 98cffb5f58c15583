# Table 4.1's protocol: 600 s healthy runs with zero true rate, a sweep of tolerances.
experiment:
  name: four_main_false_alarm
  group: ../groups/four_main.yaml
  protocol: false_alarm
  runs: 300
  seed: 1
  duration_s: 600
  trajectory: zero
  tau_deg_s: [1.0e-4, 8.0e-5, 6.0e-5, 4.0e-5, 3.0e-5, 2.5e-5, 2.3e-5, 2.0e-5, 1.7e-5, 1.4e-5, 1.0e-5]
