# Cluster member health: a step in cluster member 3 (channel 7 = 4 mains + member 3 of
# configs/groups/parity_glr_cluster.yaml) at 20 s of 60 s, w = 0. Correct = the helper reported (the member
# excluded, or the cluster isolated as a whole) and no main isolated to the end of the run;
# wrong = any main isolated. For fdi-montecarlo compare (same seeds for both strategies).
experiment:
  name: parity_glr_cluster_member_fault
  group: ../groups/parity_glr_cluster.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 7
    onset_s: 20
    magnitude_deg_s: [1.0, 0.25, 0.1, 0.05, 0.025]
