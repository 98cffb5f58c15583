group:
  name: quadrotor_mimu
  sample_rate_hz: 120
  units:
    - {name: imu1, model: ../sensors/xsens_dot_gyro.yaml}
    - {name: imu2, model: ../sensors/xsens_dot_gyro.yaml}
    - {name: imu3, model: ../sensors/xsens_dot_gyro.yaml}
    - {name: imu4, model: ../sensors/xsens_dot_gyro.yaml}
  filters: {median_window: 1, wma_half_width: 0}
  isolation:
    plugin: imu_array
    calibration_s: 6
    max_time_offset_s: 0.25
    tracking_s: 30
    retime_s: 10
    windows_s: [0.25, 0.5, 1, 2, 4]
    angle_tolerance_deg: 6
    false_alarms_per_hour: 0.01
    confirm_s: 0.05
    margin: 1.5
    stuck_epochs: 8
    noise_window_s: 1
    noise_ratio: 25
    release_s: 2
