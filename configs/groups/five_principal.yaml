# Five main gyros on the Class I cone: the costly baseline (thesis sec. 4.5). Detection uses
# the 5 leave-one-out groups; isolation the same triad rule as aux_sensor, over 5 mains.
group:
  name: five_principal
  sample_rate_hz: 100
  geometry:
    preset: class_i_cone
    n: 5
  sensors:
    model: ../sensors/main_eg1300.yaml
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection:
    tau_deg_s: 4.0e-5
  isolation:
    plugin: five_principal
    kappa: 10
    kappa_count: consecutive  # or reset_on_tie: a gap keeps the count (docs/isolation.md, reading 3)
    eps_deg_s: 0.0001     # table 4.7
    phi_deg_s: 0.0005
    # helper_tie_channel: 5  would make a tie of sensor 5 with exactly one other sensor go to
    # the other, as the thesis's own 5-main runs did (docs/isolation.md, reading 4; `reproduce`
    # sets it for tables 4.5-4.9). Unset (or 0), a tie never isolates: no sensor is favoured.
