# expect: 03_wrong_type.yaml:3: key 'group.sample_rate_hz': expected a number, got 'fast'
group:
  sample_rate_hz: fast
  name: g
  geometry: {preset: tetrahedral}
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
