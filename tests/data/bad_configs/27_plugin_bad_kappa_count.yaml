# expect: 27_plugin_bad_kappa_count.yaml:11: key 'group.isolation.kappa_count': plugin 'five_principal' (
group:
  name: bad counting rule
  geometry: {preset: class_i_cone, n: 5}
  sensors:
    model: ../../../configs/sensors/main_eg1300.yaml
  detection: {tau_deg_s: 4.0e-5}
  isolation:
    plugin: five_principal
    kappa: 10
    kappa_count: sometimes
    eps_deg_s: 0.0001
    phi_deg_s: 0.0005
