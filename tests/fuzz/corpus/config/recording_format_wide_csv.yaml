recording_format:
  name: example_wide_csv
  sample_rate_hz: 100
  match: timestamp
  time_column: time_ms
  time_unit: ms
  rate_unit: rad_s
  skip_zero_rows: true
  delimiter: ","
  units:
    - name: a
      file: "imus.csv*"
      columns: [a_wx, a_wy, a_wz]
    - name: b
      file: "imus.csv*"
      columns: [b_wx, b_wy, b_wz]
    - name: c
      file: "imus.csv*"
      columns: [c_wx, c_wy, c_wz]
