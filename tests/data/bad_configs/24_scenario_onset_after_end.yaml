# expect: 24_scenario_onset_after_end.yaml:8: key 'scenario.groups[0].faults[0].onset_s': the onset must come before the end of the scenario
scenario:
  name: x
  duration_s: 5
  groups:
    - id: gyro
      config: ../../../configs/groups/four_main.yaml
      faults: [{type: step, channel: 1, onset_s: 9, magnitude_deg_s: 0.1}]
