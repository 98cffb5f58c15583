# expect: 02_unknown_key.yaml:8: key 'group.filters.median_windw': unknown key
group:
  name: g
  geometry: {preset: tetrahedral}
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
  filters:
    median_windw: 3
