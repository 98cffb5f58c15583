# expect: 17_missing_plugin.yaml:11: key 'group.isolation.plugin': plugin 'aux_sensr' (fdi_strategy_aux_sensr.so): file not found
group:
  name: typo
  geometry: {preset: tetrahedral}
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
  helper:
    count: 1
    axis: [0.542227, -0.320965, 0.776512]
    model: ../../../configs/sensors/aux_eg120.yaml
  isolation: {plugin: aux_sensr, eps_deg_s: 0.0025, phi_deg_s: 0.0125}
