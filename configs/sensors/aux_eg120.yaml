# Auxiliary 5th gyro: EMCORE-Hawkeye EG-120 FOG Digital (thesis sec. 4.1.3.1), ~1/10 the price.
sensor_model:
  name: EMCORE EG-120 FOG (aux)
  price_usd: 3700
  bias_initial_sigma_deg_h: 1.0
  noise_sigma_deg_h: 1.0
  bias_rw_sigma_deg_h: 0.02
  range_deg_s: 250
  misalignment_sigma_mrad: 0
