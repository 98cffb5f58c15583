# Four main gyros + a cluster of 12 CRS07-02S MEMS gyros on the 5th axis, validated by
# k-nearest neighbours (thesis sec. 3.4): k = 6, rho = 0.1 deg/s. Same axis as aux_sensor.yaml.
group:
  name: knn_cluster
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
    plugin: knn_cluster
    kappa: 10
    kappa_count: consecutive  # or reset_on_tie: a gap keeps the count (docs/isolation.md, reading 3)
    eps_deg_s: 0.05       # the thesis (A.24-A.35) uses 0.0025: see docs/isolation.md
    phi_deg_s: 0.15       # table A.27 (see docs/isolation.md)
    k_neighbors: 6
    rho_deg_s: 0.10
