# Four Xsens DOT IMUs on one plate under a quadrotor (data/quadrotor-mimu): co-aligned 3-axis
# units, 12 channels (unit x axis), 120 Hz. One configuration for every flight: nothing here is
# tuned to one path (docs/real-data.md says how each value was chosen).
group:
  name: quadrotor_mimu
  sample_rate_hz: 120
  units:
    - {name: imu1, model: ../sensors/xsens_dot_gyro.yaml}
    - {name: imu2, model: ../sensors/xsens_dot_gyro.yaml}
    - {name: imu3, model: ../sensors/xsens_dot_gyro.yaml}
    - {name: imu4, model: ../sensors/xsens_dot_gyro.yaml}
  # no thesis filters: the strategy reads raw samples (its calibration measures the real noise,
  # and a median/WMA would smear the time offsets it estimates)
  filters: {median_window: 1, wma_half_width: 0}
  isolation:
    plugin: imu_array
    calibration_s: 6            # healthy data before the first test
    max_time_offset_s: 0.25     # time offsets searched between units (+-30 samples)
    tracking_s: 30              # biases and noise follow this slowly while healthy
    retime_s: 10                # time offsets re-estimated on each 10 s of healthy data
    windows_s: [0.25, 0.5, 1, 2, 4]
    angle_tolerance_deg: 6      # integrated disagreement of one channel with the others
    false_alarms_per_hour: 0.01 # budget for the part of the threshold that scales with the noise seen
    confirm_s: 0.05
    margin: 1.5
    stuck_epochs: 8             # identical raw outputs on all three axes: a frozen unit
    noise_window_s: 1           # residual power over 1 s against the channel's own healthy level:
    noise_ratio: 25             #   noise added (5x the rms) fires
    release_s: 2
