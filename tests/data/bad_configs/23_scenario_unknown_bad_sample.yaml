# expect: 23_scenario_unknown_bad_sample.yaml:9: key 'scenario.groups[0].bad_samples[0].kind': unknown bad-sample kind 'garbage'
scenario:
  name: x
  duration_s: 5
  groups:
    - id: gyro
      config: ../../../configs/groups/four_main.yaml
      bad_samples:
        - {kind: garbage, epoch: 10, channel: 1}
