# expect: 18_plugin_rejects_setting.yaml:12: key 'group.isolation.kappa': plugin 'aux_sensor'
group:
  name: bad setting
  geometry: {preset: tetrahedral}
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
  helper:
    count: 1
    axis: [0.542227, -0.320965, 0.776512]
    model: ../../../configs/sensors/aux_eg120.yaml
  isolation:
    kappa: ten
    plugin: aux_sensor
    eps_deg_s: 0.0025
    phi_deg_s: 0.0125
