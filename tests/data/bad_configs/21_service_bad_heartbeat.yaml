# expect: 21_service_bad_heartbeat.yaml:3: key 'service.heartbeat_ms': must be between 10 and 3600000
service:
  heartbeat_ms: 0
  groups:
    - {id: gyro, config: ../../../configs/groups/four_main.yaml}
