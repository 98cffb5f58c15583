# Table 4.7's marginal row, finely: how the correct-isolation rate of five_principal rises
# across the noise-free threshold of eq. 3.7 for sensor 1 (5e-4 / 1.934 = 2.585e-4 deg/s).
# Protocol SI (60 s runs, a step in sensor 1 at 20 s, w = 0) with table 4.7's settings
# (kappa 10, eps 1e-4, phi 5e-4: the group's own). The thesis reads 39 % [33.45, 44.77] at
# 2.5e-4 deg/s with a mean delay of 10.7 s; where ours reaches 39 %, and with what delay, is
# in docs/isolation.md ("How far table 4.7's row is").
experiment:
  name: five_principal_knife_edge
  group: ../groups/five_principal.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 60
  trajectory: zero
  fault:
    type: step
    channel: 1
    onset_s: 20
    magnitude_deg_s: [0.00025, 0.000252, 0.000254, 0.000256, 0.000258]
