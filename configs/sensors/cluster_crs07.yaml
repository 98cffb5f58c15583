# Cluster member: Silicon Sensing CRS07-02S MEMS gyro (thesis sec. 4.1.3.2).
sensor_model:
  name: Silicon Sensing CRS07-02S (cluster member)
  price_usd: 300
  bias_initial_sigma_deg_h: 100
  noise_sigma_deg_s: 0.05          # note deg/s: 180 deg/h (sec. 4.6.1)
  bias_rw_sigma_deg_h: 10
  range_deg_s: 100
  misalignment_sigma_mrad: 0
