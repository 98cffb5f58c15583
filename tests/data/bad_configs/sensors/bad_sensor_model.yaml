sensor_model:
  name: referenced from 15_bad_sensor_inside_group.yaml
  bias_initial_sigma_deg_h: 0.01
  noise_sigma_deg_h: loud
  bias_rw_sigma_deg_h: 0.001
  range_deg_s: 343
