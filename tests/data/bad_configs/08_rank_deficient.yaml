# expect: 08_rank_deficient.yaml:5: key 'group.geometry': H is rank-deficient
group:
  name: planar
  geometry:
    rows: [[1, 0, 0], [0, 1, 0], [0.7071067811865476, 0.7071067811865476, 0], [0.7071067811865476, -0.7071067811865476, 0]]
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
