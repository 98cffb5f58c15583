group:
  name: parity_glr_cluster
  sample_rate_hz: 100
  geometry:
    preset: tetrahedral
  sensors:
    model: ../sensors/main_eg1300.yaml
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection:
    tau_deg_s: 4.0e-5
  helper:
    count: 12
    axis: [0.542227, -0.320965, 0.776512]
    model: ../sensors/cluster_crs07.yaml
  isolation:
    plugin: parity_glr
    false_alarms_per_hour: 0.001
    window_s: 1.5
    calibration_s: 5
    margin: 16
    confirm_epochs: 10
