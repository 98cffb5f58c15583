# expect: 07_missing_sensor_file.yaml:6: key 'group.sensors.model': sensor model file 'no_such_sensor.yaml' not found
group:
  name: g
  geometry: {preset: tetrahedral}
  sensors:
    model: no_such_sensor.yaml
