# Five main gyros on the Class I cone (the costly baseline, as five_principal.yaml) with the
# noise-weighted parity strategy: 2 parity dof among equal sensors, no helper.
group:
  name: parity_glr_five_main
  sample_rate_hz: 100
  geometry:
    preset: class_i_cone
    n: 5
  sensors:
    model: ../sensors/main_eg1300.yaml
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection:
    tau_deg_s: 4.0e-5        # not used by this strategy (it owns detection)
  isolation:
    plugin: parity_glr
    false_alarms_per_hour: 0.001
    window_s: 1.5
    calibration_s: 5
    margin: 16
    confirm_epochs: 10
