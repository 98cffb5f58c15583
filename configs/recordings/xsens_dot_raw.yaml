# A raw Xsens DOT session as the units exported it (data/quadrotor-mimu/raw/): one CSV per unit,
# Xsens_DOT<n>_<address>_<date>_<time>.csv(.gz). The units started at different times, so rows
# are matched by SampleTimeFine, each unit's clock in microseconds: all units tick on the same
# 8333 us grid. The first row of a unit may be all zeros (start-up); a unit can drop or repeat
# a sample. SampleTimeFine is a uint32 counter: it wraps every 2^32 us (71.6 min), which the
# loader unwraps.
recording_format:
  name: xsens_dot_raw            # shown in messages
  # The epoch grid. The DOT's period is 8333 us exactly (1e6 / 8333 = 120.0048 Hz), not 1/120 s:
  # at 120 Hz the grid would slip 0.33 us per sample and after ~52 s (6250 samples) rows would
  # fall more than a quarter period off it and be rejected as out of grid.
  sample_rate_hz: 120.00480019
  match: timestamp               # rows go to epoch round((t - t0) * rate), t0 = latest first sample over the units
  time_column: SampleTimeFine    # the unit's sample clock
  time_unit: us                  # s | ms | us | ns
  rate_unit: deg_s               # deg_s | rad_s; the loader converts to deg/s
  specific_force_unit: m_s2      # unit of the specific force columns (m_s2 | g), read by accelerometer groups
  skip_zero_rows: true           # each unit's leading all-zero rows (start-up) are not samples
  delimiter: ","                 # the rows end with ", " (an empty trailing field): tolerated
  units:                         # name = the unit's name in the group; file = glob in the session's directory
    - name: dot1
      file: "Xsens_DOT1_*.csv*"
      columns: [Gyr_X, Gyr_Y, Gyr_Z]   # the x, y, z rate columns, by header name (gyro groups)
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]   # x, y, z specific force (accelerometer groups)
    - name: dot2
      file: "Xsens_DOT2_*.csv*"
      columns: [Gyr_X, Gyr_Y, Gyr_Z]
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]
    - name: dot4
      file: "Xsens_DOT4_*.csv*"
      columns: [Gyr_X, Gyr_Y, Gyr_Z]
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]
    - name: dot7
      file: "Xsens_DOT7_*.csv*"
      columns: [Gyr_X, Gyr_Y, Gyr_Z]
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]
