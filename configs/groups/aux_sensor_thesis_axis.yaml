# aux_sensor with a thesis-like 5th axis, for reproducing tables A.9-A.19 only (not for use:
# aux_sensor.yaml's axis conditions every triad better, worst 6.38 against 10.29 here, and
# isolates smaller faults). The thesis never states its axis. This one (azimuth 83 deg,
# elevation 42 deg) came from a noise-free search of the sphere against the outcomes of
# tables A.9-A.13 at small steps, as docs/isolation.md ("The 5th axis") describes:
#   fdi-montecarlo reproduce A.13 --group configs/groups/aux_sensor_thesis_axis.yaml
group:
  name: aux_sensor_thesis_axis
  sample_rate_hz: 100
  geometry:
    preset: tetrahedral
  sensors:
    model: ../sensors/main_eg1300.yaml
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection:
    tau_deg_s: 4.0e-5
  helper:
    count: 1
    axis: [0.090567, 0.737606, 0.669131]
    model: ../sensors/aux_eg120.yaml
  isolation:
    plugin: aux_sensor
    kappa: 10
    kappa_count: consecutive  # or reset_on_tie: a gap keeps the count (docs/isolation.md, reading 3)
    eps_deg_s: 0.0025     # table A.13
    phi_deg_s: 0.0125
