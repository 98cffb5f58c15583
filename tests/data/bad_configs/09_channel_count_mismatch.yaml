# expect: 09_channel_count_mismatch.yaml:6: key 'group.sensors': lists 2 sensors but the geometry has 4 axes
group:
  name: g
  geometry: {preset: tetrahedral}
  sensors:
    - model: ../../../configs/sensors/main_eg1300.yaml
    - model: ../../../configs/sensors/main_eg1300.yaml
