# Ramp isolation (the thesis's RI protocol, shortened: a ramp in sensor 1 from 20 s, w = 0)
# with the noise-weighted parity strategy. The thesis runs 1820 s because its aux rule needs
# up to 1420 s for its smallest ramps; parity_glr isolates the ramps below within seconds, so
# 120 s runs suffice (a run without isolation by then counts as not isolated).
experiment:
  name: parity_glr_ramp_isolation
  group: ../groups/parity_glr.yaml
  protocol: isolation
  runs: 300
  seed: 1
  duration_s: 120
  trajectory: zero
  fault:
    type: ramp
    channel: 1
    onset_s: 20
    slope_deg_s2: [1e-3, 5e-4, 3e-4, 2e-4, 1e-4, 5e-5]
