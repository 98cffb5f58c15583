# expect: 12_unknown_top_level.yaml:2: key 'sensor_group': unknown top-level key
sensor_group:
  name: g
