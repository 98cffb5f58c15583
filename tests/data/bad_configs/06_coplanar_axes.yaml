# expect: 06_coplanar_axes.yaml:5: key 'group.geometry': sensors 1, 2 and 3 are coplanar
group:
  name: flat
  geometry:
    rows:
      - [1, 0, 0]
      - [0, 1, 0]
      - [0.7071067811865476, 0.7071067811865476, 0]
      - [0, 0, 1]
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
