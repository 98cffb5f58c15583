# Main gyro: EMCORE-Hawkeye EG-1300 Lithium-Niobate FOG (thesis sec. 4.1.1).
sensor_model:
  name: EMCORE EG-1300 FOG (main)
  price_usd: 35000
  bias_initial_sigma_deg_h: 0.01   # sigma_B0, turn-on bias
  noise_sigma_deg_h: 0.01          # sigma_nu, white noise per 100 Hz sample
  bias_rw_sigma_deg_h: 0.001       # sigma_eta of eq. 2.34 (bias step = eta * dt)
  range_deg_s: 343                 # saturation
  misalignment_sigma_mrad: 0       # the thesis states no misalignment for its runs
