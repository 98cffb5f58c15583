service:
  name: fdi-service
  domain_id: 0
  log_level: info
  heartbeat_ms: 1000
  deadline_ms: 200
  liveliness_lease_ms: 1000
  alignment:
    buffer_epochs: 64
    timeout_ms: 50
  groups:
    - id: gyro
      quantity: angular_rate
      config: groups/aux_sensor.yaml
    - id: accel
      quantity: specific_force
      config: groups/accel_aux_sensor.yaml
