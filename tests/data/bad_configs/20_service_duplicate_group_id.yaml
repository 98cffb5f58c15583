# expect: 20_service_duplicate_group_id.yaml:6: key 'service.groups[1].id': duplicate group id 'gyro'
service:
  groups:
    - id: gyro
      config: ../../../configs/groups/four_main.yaml
    - id: gyro
      config: ../../../configs/groups/five_main.yaml
