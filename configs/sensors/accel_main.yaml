# Main accelerometer for the service demo. The thesis gives no accelerometer specs for its
# simulations, so these are the EG-1300 gyro's specs scaled by 180 (m/s^2 per deg/s): the FDI
# chain is linear, so the accelerometer group then behaves exactly like the gyro group,
# false-alarm rate included, with its thresholds scaled by the same factor.
sensor_model:
  name: navigation-grade accelerometer (scaled EG-1300, illustrative)
  bias_initial_sigma_m_s2: 5.0e-4
  noise_sigma_m_s2: 5.0e-4      # per 100 Hz sample
  bias_rw_sigma_m_s2: 5.0e-5
  range_m_s2: 160               # about 16 g
