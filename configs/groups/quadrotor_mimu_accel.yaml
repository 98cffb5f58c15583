# The accelerometers of the four Xsens DOT units of quadrotor_mimu.yaml (data/quadrotor-mimu):
# co-aligned 3-axis units, 12 channels (unit x axis) of specific force in m/s^2, 120 Hz, read
# from the recordings' Acc_X/Y/Z columns (specific_force_columns in configs/recordings/*.yaml).
# Gravity and the body's acceleration are common to all units and cancel in the residuals; the
# units' offsets are removed by the calibration as the gyros' are. One configuration for every
# flight: docs/real-data.md ("Accelerometers") says how each value was chosen.
group:
  name: quadrotor_mimu_accel
  sample_rate_hz: 120
  units:
    - {name: imu1, model: ../sensors/xsens_dot_accel.yaml}
    - {name: imu2, model: ../sensors/xsens_dot_accel.yaml}
    - {name: imu3, model: ../sensors/xsens_dot_accel.yaml}
    - {name: imu4, model: ../sensors/xsens_dot_accel.yaml}
  filters: {median_window: 1, wma_half_width: 0}
  isolation:
    plugin: imu_array
    calibration_s: 6
    max_time_offset_s: 0.25
    tracking_s: 30
    retime_s: 10
    windows_s: [0.25, 0.5, 1, 2, 4]
    velocity_tolerance_m_s: 1.2   # integrated disagreement of one channel with the others (m/s): 1.95x the largest healthy one
    false_alarms_per_hour: 0.01
    confirm_s: 0.05
    margin: 1.5
    stuck_epochs: 8
    noise_window_s: 1
    noise_ratio: 25
    release_s: 2
