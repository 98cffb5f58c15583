# Beyond the tables: a cyclic fault (sec. 2.2.3, mode 4) of growing amplitude in sensor 2.
experiment:
  name: four_main_cyclic_detection
  group: ../groups/four_main.yaml
  protocol: detection
  runs: 100
  seed: 7
  duration_s: 60
  trajectory: thesis_eq_4_1
  tau_deg_s: [4.0e-5, 1.0e-4]
  fault:
    type: cyclic
    channel: 2
    onset_s: 20
    frequency_hz: 0.06
    amplitude_deg_s: [1.0e-5, 3.0e-5, 1.0e-4, 3.0e-4]
