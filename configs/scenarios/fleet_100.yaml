# Written by scripts/fleet-configs.sh: 100 vehicles, one group each (ids veh001..veh100).
# Regenerate: scripts/fleet-configs.sh --count 100 --shards 2 --out configs/fleet (then this file moves to configs/scenarios/fleet_100.yaml).
# Vehicles veh001..veh100, each the aux_sensor group (4 mains + 1 helper = 5 channels) at 100 Hz; each its own noise streams.
scenario:
  name: fleet_100
  duration_s: 30
  real_time: true
  start_delay_s: 2.0
  seed: 16
  trajectory: thesis_eq_4_1
  fleet: {count: 100, id: veh, quantity: angular_rate, config: ../groups/aux_sensor.yaml}
