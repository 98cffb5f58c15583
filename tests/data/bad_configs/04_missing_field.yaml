# expect: 04_missing_field.yaml:3: key 'sensor_model.range_deg_s': missing required key
sensor_model:
  name: no range
  bias_initial_sigma_deg_h: 0.01
  noise_sigma_deg_h: 0.01
  bias_rw_sigma_deg_h: 0.001
