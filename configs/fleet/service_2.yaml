# Written by scripts/fleet-configs.sh: shard 2 of 2, vehicles veh051..veh100.
service:
  name: fleet-shard-2
  domain_id: 0
  log_level: info
  heartbeat_ms: 1000
  deadline_ms: 200
  liveliness_lease_ms: 1000
  group_filter: true     # receive only these groups (false: all, the others count as unknown_group)
  groups:
    - {id: veh051, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh052, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh053, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh054, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh055, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh056, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh057, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh058, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh059, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh060, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh061, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh062, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh063, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh064, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh065, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh066, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh067, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh068, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh069, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh070, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh071, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh072, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh073, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh074, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh075, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh076, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh077, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh078, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh079, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh080, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh081, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh082, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh083, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh084, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh085, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh086, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh087, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh088, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh089, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh090, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh091, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh092, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh093, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh094, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh095, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh096, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh097, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh098, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh099, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh100, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
