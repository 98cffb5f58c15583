# Four main accelerometers (tetrahedron) + one low-grade aux accelerometer on the same 5th
# axis as the gyro aux group. Every threshold is the gyro group's times 180 (see
# ../sensors/accel_main.yaml), in m/s^2.
group:
  name: accel_aux_sensor
  sample_rate_hz: 100
  geometry:
    preset: tetrahedral
  sensors:
    model: ../sensors/accel_main.yaml
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection:
    tau_deg_s: 7.2e-3     # in the group's unit (m/s^2 here): 4e-5 x 180
  helper:
    count: 1
    axis: [0.542227, -0.320965, 0.776512]
    model: ../sensors/accel_aux.yaml
  isolation:
    plugin: aux_sensor
    kappa: 10
    eps_m_s2: 0.45
    phi_m_s2: 2.25
