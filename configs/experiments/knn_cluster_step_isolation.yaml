# Step isolation (protocol SI): 60 s runs, a step in sensor 1 at 20 s, w = 0, the group's
# own isolation settings (configs/groups/knn_cluster.yaml). Correct/wrong isolation rates with 95 %
# Clopper-Pearson intervals; delays over correct isolations.
experiment:
  name: knn_cluster_step_isolation
  group: ../groups/knn_cluster.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [0.5, 0.25, 0.2, 0.15, 0.1, 0.075, 0.05]
