# The FDI service's default config: gyros and accelerometers as two groups.
# Swap a group's isolation strategy by pointing its `config` at another group file
# (groups/aux_sensor.yaml, groups/knn_cluster.yaml, groups/five_principal.yaml, or
# groups/parity_glr.yaml: the same hardware as aux_sensor.yaml with the noise-weighted parity
# strategy, its fault estimates in health; docs/parity.md): no rebuild.
service:
  name: fdi-service
  domain_id: 0             # --domain N overrides
  log_level: info
  heartbeat_ms: 1000       # health is published on every change and at least this often
  deadline_ms: 200         # DDS deadline per sample instance; a channel silent this long is STALE
  liveliness_lease_ms: 1000
  alignment:
    buffer_epochs: 64      # epochs held while channels are aligned
    timeout_ms: 50         # an incomplete epoch is processed (without the missing channel) after this
  groups:
    - id: gyro
      quantity: angular_rate       # values in deg/s
      config: groups/aux_sensor.yaml
    - id: accel
      quantity: specific_force     # values in m/s^2
      config: groups/accel_aux_sensor.yaml
