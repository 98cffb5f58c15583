# Four main gyros in the tetrahedral arrangement of eq. 2.45 (GDOP 1.5): detection only.
group:
  name: four_main
  sample_rate_hz: 100
  geometry:
    preset: tetrahedral
  sensors:
    model: ../sensors/main_eg1300.yaml
  filters:
    median_window: 3        # l
    median_z_limit: 1.0     # z_lim (dimensionless)
    wma_half_width: 2       # m: weights (1 2 3 2 1)/9
  detection:
    tau_deg_s: 4.0e-5       # the isolation tables' tau
