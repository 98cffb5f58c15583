# expect: 10_unknown_fault_type.yaml:9: key 'experiment.fault.type': unknown fault type 'wobble'
experiment:
  name: e
  group: ../../../configs/groups/four_main.yaml
  protocol: detection
  duration_s: 60
  fault:
    channel: 1
    type: wobble
    onset_s: 20
