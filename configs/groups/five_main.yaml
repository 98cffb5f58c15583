# Five main gyros on the Class I cone (alpha = 54.736 deg, 72 deg apart; GDOP 3/sqrt(5)):
# the thesis's costly 'standard' configuration.
group:
  name: five_main
  sample_rate_hz: 100
  geometry:
    preset: class_i_cone
    n: 5
  sensors:
    model: ../sensors/main_eg1300.yaml
  filters:
    median_window: 3
    median_z_limit: 1.0
    wma_half_width: 2
  detection:
    tau_deg_s: 4.0e-5
