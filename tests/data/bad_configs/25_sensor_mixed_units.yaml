# expect: 25_sensor_mixed_units.yaml:5: key 'sensor_model.noise_sigma_deg_h': mixes units
sensor_model:
  name: confused accelerometer
  bias_initial_sigma_m_s2: 0.001
  noise_sigma_deg_h: 0.01
  bias_rw_sigma_m_s2: 0.0001
  range_m_s2: 100
