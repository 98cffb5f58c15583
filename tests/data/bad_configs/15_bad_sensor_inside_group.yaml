# expect: bad_sensor_model.yaml:4: key 'sensor_model.noise_sigma_deg_h': expected a number, got 'loud'
group:
  name: g
  geometry: {preset: tetrahedral}
  sensors:
    model: sensors/bad_sensor_model.yaml
