# expect: 05_negative_sigma.yaml:5: key 'sensor_model.bias_initial_sigma_deg_h': must be >= 0
sensor_model:
  name: negative
  noise_sigma_deg_h: 0.01
  bias_initial_sigma_deg_h: -0.5
  bias_rw_sigma_deg_h: 0.001
  range_deg_s: 343
