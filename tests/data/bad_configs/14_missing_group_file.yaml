# expect: 14_missing_group_file.yaml:4: key 'experiment.group': group file 'nowhere/four_main.yaml' not found
experiment:
  name: e
  group: nowhere/four_main.yaml
  protocol: false_alarm
  duration_s: 600
