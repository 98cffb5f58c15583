# One flight segment of the quadrotor-mimu dataset (data/quadrotor-mimu/horizontal/path_N/):
# four Xsens DOT units, one CSV per unit, IMU_1.csv.gz .. IMU_4.csv.gz. Each file starts at the
# same instant (`time` = 0) with one row per 1/120 s, so rows are matched by their index; the
# time column is only checked. Note: some paths' units are 1-4 samples apart in time (see the
# dataset's README); the loader does not compensate that.
recording_format:
  name: quadrotor_mimu_paths     # shown in messages
  sample_rate_hz: 120            # the epoch grid: one row per epoch
  match: row                     # row i of every unit is epoch i (row | timestamp)
  time_column: time              # checked in row mode: never backwards, and 1/120 s per row
  time_unit: s                   # unit of the time column (s | ms | us | ns)
  rate_unit: deg_s               # unit of the rate columns (deg_s | rad_s); the loader converts to deg/s
  specific_force_unit: m_s2      # unit of the specific force columns (m_s2 | g), read by accelerometer groups
  skip_zero_rows: true           # leading all-zero rows (start-up) are cut, only as many as every unit has
  delimiter: ","                 # field separator
  units:                         # in group order; name = the unit's name in the group
    - name: imu1
      file: "IMU_1.csv*"         # file name or glob in the path's directory (plain or .gz)
      columns: [Gyr_X, Gyr_Y, Gyr_Z]   # the x, y, z rate columns, by header name (gyro groups)
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]   # x, y, z specific force (accelerometer groups)
    - name: imu2
      file: "IMU_2.csv*"
      columns: [Gyr_X, Gyr_Y, Gyr_Z]
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]
    - name: imu3
      file: "IMU_3.csv*"
      columns: [Gyr_X, Gyr_Y, Gyr_Z]
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]
    - name: imu4
      file: "IMU_4.csv*"
      columns: [Gyr_X, Gyr_Y, Gyr_Z]
      specific_force_columns: [Acc_X, Acc_Y, Acc_Z]
