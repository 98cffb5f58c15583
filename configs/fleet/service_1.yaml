# Written by scripts/fleet-configs.sh: shard 1 of 2, vehicles veh001..veh050.
service:
  name: fleet-shard-1
  domain_id: 0
  log_level: info
  heartbeat_ms: 1000
  deadline_ms: 200
  liveliness_lease_ms: 1000
  group_filter: true     # receive only these groups (false: all, the others count as unknown_group)
  groups:
    - {id: veh001, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh002, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh003, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh004, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh005, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh006, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh007, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh008, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh009, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh010, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh011, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh012, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh013, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh014, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh015, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh016, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh017, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh018, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh019, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh020, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh021, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh022, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh023, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh024, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh025, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh026, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh027, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh028, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh029, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh030, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh031, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh032, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh033, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh034, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh035, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh036, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh037, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh038, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh039, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh040, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh041, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh042, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh043, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh044, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh045, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh046, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh047, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh048, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh049, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
    - {id: veh050, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
