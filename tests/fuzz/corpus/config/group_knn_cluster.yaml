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
    kappa_count: consecutive
    eps_deg_s: 0.05
    phi_deg_s: 0.15
    k_neighbors: 6
    rho_deg_s: 0.10
