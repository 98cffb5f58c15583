# expect: 11_two_sweeps.yaml:12: key 'experiment.fault.frequency_hz': only one fault parameter may be a list
experiment:
  name: e
  group: ../../../configs/groups/four_main.yaml
  protocol: detection
  duration_s: 60
  fault:
    type: cyclic
    channel: 2
    onset_s: 20
    amplitude_deg_s: [1e-4, 2e-4]
    frequency_hz: [0.1, 0.2]
