sensor_model:
  name: EMCORE EG-1300 FOG (main)
  price_usd: 35000
  bias_initial_sigma_deg_h: 0.01
  noise_sigma_deg_h: 0.01
  bias_rw_sigma_deg_h: 0.001
  range_deg_s: 343
  misalignment_sigma_mrad: 0
