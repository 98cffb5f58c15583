# Example of the other layout: one wide CSV holding every unit's columns, here three units a, b, c
# in rad/s with a millisecond timestamp:
#   time_ms,a_wx,a_wy,a_wz,b_wx,b_wy,b_wz,c_wx,c_wy,c_wz
# Every unit names the same file; load_recording is then given that file (or the directory
# holding it). tests/data/recordings/wide/imus.csv is such a file.
recording_format:
  name: example_wide_csv         # shown in messages
  sample_rate_hz: 100            # the epoch grid
  match: timestamp               # by time_ms: a missing row is a dropped sample (row | timestamp)
  time_column: time_ms           # one time column for all units
  time_unit: ms                  # s | ms | us | ns
  rate_unit: rad_s               # deg_s | rad_s; the loader converts to deg/s
  skip_zero_rows: true           # each unit's leading all-zero rows (start-up) are not samples
  delimiter: ","                 # field separator
  units:
    - name: a
      file: "imus.csv*"          # the same file for every unit: a wide CSV
      columns: [a_wx, a_wy, a_wz]   # x, y, z rate columns, by header name
    - name: b
      file: "imus.csv*"
      columns: [b_wx, b_wy, b_wz]
    - name: c
      file: "imus.csv*"
      columns: [c_wx, c_wy, c_wz]
