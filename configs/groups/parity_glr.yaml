# Four main gyros + the EG-120 aux sensor (same axis as aux_sensor.yaml), with the
# noise-weighted parity strategy (beyond the thesis; docs/parity.md). It owns detection:
# its chi-square threshold comes from the false-alarm budget below, not from tau.
group:
  name: parity_glr
  sample_rate_hz: 100
  geometry:
    preset: tetrahedral
  sensors:
    model: ../sensors/main_eg1300.yaml
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection:
    tau_deg_s: 4.0e-5        # not used by this strategy (it owns detection)
  helper:
    count: 1
    axis: [0.542227, -0.320965, 0.776512]
    model: ../sensors/aux_eg120.yaml
  isolation:
    plugin: parity_glr
    false_alarms_per_hour: 0.001
    window_s: 1.5
    calibration_s: 5
    margin: 16               # log-likelihood-ratio gap: best hypothesis e^8 x more likely
    confirm_epochs: 10
