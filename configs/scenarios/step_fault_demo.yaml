# The live demo: gyros and accelerometers at 100 Hz in real time; at t = 8 s gyro sensor 2
# (channel_id 1) steps by 0.1 deg/s. The service detects it, isolates sensor 2 with the aux
# sensor and keeps publishing the estimate from sensors 1, 3 and 4.
scenario:
  name: step_fault_demo
  duration_s: 16
  real_time: true
  start_delay_s: 1.5       # discovery before the first epoch
  seed: 2020
  trajectory: thesis_eq_4_1
  groups:
    - id: gyro
      quantity: angular_rate
      config: ../groups/aux_sensor.yaml
      faults:
        - {type: step, channel: 2, onset_s: 8.0, magnitude_deg_s: 0.1}
    - id: accel
      quantity: specific_force
      config: ../groups/accel_aux_sensor.yaml
      trajectory: {constant_m_s2: [0.0, 0.0, -9.80665]}   # level and still: gravity only
