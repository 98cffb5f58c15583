# Step isolation (SI: 60 s, a step in sensor 1 at 20 s, w = 0) with the noise-weighted parity strategy and
# the 12-member MEMS cluster (configs/groups/parity_glr_cluster.yaml); compare knn_cluster_step_isolation.yaml.
experiment:
  name: parity_glr_cluster_step_isolation
  group: ../groups/parity_glr_cluster.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [0.25, 0.1, 0.05, 0.025, 0.01, 0.005]
