# expect: 22_service_plugin_missing.yaml:6: key 'service.groups[0].config': plugin 'no_such_plugin'
service:
  groups:
    - id: gyro
      config:
        name: inline group
        geometry: {preset: tetrahedral}
        sensors: {model: ../../../configs/sensors/main_eg1300.yaml}
        isolation: {plugin: no_such_plugin}
