# expect: 26_helper_fault_detection_protocol.yaml:12: key 'experiment.fault.channel': a fault in a helper channel (the aux sensor or a cluster member) needs protocol: isolation
experiment:
  name: x
  group: ../../../configs/groups/aux_sensor.yaml
  protocol: detection
  runs: 3
  seed: 1
  duration_s: 10
  trajectory: zero
  fault:
    type: step
    channel: 5
    onset_s: 2
    magnitude_deg_s: 0.1
