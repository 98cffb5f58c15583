# Five main gyros on the Class I cone (the hardware of configs/groups/five_principal.yaml),
# isolated by the example strategy parity_vote. Self-contained (the sensor model inline), so
# it can live anywhere: point a service config's group `config:` at it.
group:
  name: five_main_parity_vote
  sample_rate_hz: 100
  geometry:
    preset: class_i_cone
    n: 5
  sensors:
    model:                           # EMCORE EG-1300 FOG, as configs/sensors/main_eg1300.yaml
      name: EMCORE EG-1300 FOG (main)
      bias_initial_sigma_deg_h: 0.01
      noise_sigma_deg_h: 0.01
      bias_rw_sigma_deg_h: 0.001
      range_deg_s: 343
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection:
    tau_deg_s: 4.0e-5
  isolation:
    plugin: parity_vote
    kappa: 10
    margin: 1.2            # the best GLR must beat the runner-up by 20 % (five signatures in a plane: 36 deg apart)
