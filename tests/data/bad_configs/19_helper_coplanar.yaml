# expect: 19_helper_coplanar.yaml:9: key 'group.helper.axis': with the helper as sensor 5: sensors 1, 4 and 5 are coplanar
group:
  name: x axis helper
  geometry: {preset: tetrahedral}
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
  helper:
    count: 1
    axis: [1, 0, 0]
    model: ../../../configs/sensors/aux_eg120.yaml
