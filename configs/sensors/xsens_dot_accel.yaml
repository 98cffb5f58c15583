# Xsens DOT accelerometer axis (MEMS), for the same units as xsens_dot_gyro.yaml: range +-16 g,
# a few hundredths of m/s^2 of noise per 120 Hz sample at rest, turn-on offsets of a few tenths.
# In flight, motor vibration makes the units differ by 1-5 m/s^2 rms sample to sample (measured,
# docs/real-data.md "Accelerometers"): the imu_array strategy measures that noise online instead
# of trusting this sheet.
sensor_model:
  name: Xsens DOT accelerometer axis (MEMS)
  price_usd: 100
  bias_initial_sigma_m_s2: 0.3
  noise_sigma_m_s2: 0.02
  bias_rw_sigma_m_s2: 0.002
  range_m_s2: 156.9             # +-16 g
  misalignment_sigma_mrad: 35   # co-alignment of the plate's units: 0.8-2.1 deg measured
