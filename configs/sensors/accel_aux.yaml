# Low-grade auxiliary accelerometer: the EG-120 gyro's specs scaled by 180, as accel_main.yaml.
sensor_model:
  name: low-grade accelerometer (scaled EG-120, illustrative)
  bias_initial_sigma_m_s2: 0.05
  noise_sigma_m_s2: 0.05
  bias_rw_sigma_m_s2: 1.0e-3
  range_m_s2: 160
