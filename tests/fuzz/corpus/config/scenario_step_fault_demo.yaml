scenario:
  name: step_fault_demo
  duration_s: 16
  real_time: true
  start_delay_s: 1.5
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
      trajectory: {constant_m_s2: [0.0, 0.0, -9.80665]}
