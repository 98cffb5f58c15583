# Xsens DOT gyro axis (MEMS), as measured in data/quadrotor-mimu (README there): about
# 0.05-0.07 deg/s noise per 120 Hz sample at rest, turn-on offsets of up to ~3 deg/s.
# In flight, motor vibration makes the units differ by 2-10 deg/s rms sample to sample: the
# imu_array strategy measures that noise online instead of trusting this sheet.
sensor_model:
  name: Xsens DOT gyro axis (MEMS)
  price_usd: 100
  bias_initial_sigma_deg_s: 3.0
  noise_sigma_deg_s: 0.07
  bias_rw_sigma_deg_s: 0.01
  range_deg_s: 2000
  misalignment_sigma_mrad: 35   # co-alignment of the plate's units: 0.8-2.1 deg measured
