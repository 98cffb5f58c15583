# Table A.4's protocol: 60 s runs, a step in sensor 1 at 20 s, true rate of eq. 4.1.
experiment:
  name: four_main_step_detection
  group: ../groups/four_main.yaml
  protocol: detection
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: thesis_eq_4_1
  tau_deg_s: 4.0e-5
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [6.0e-5, 5.0e-5, 4.0e-5, 3.0e-5, 2.0e-5, 1.0e-5]
