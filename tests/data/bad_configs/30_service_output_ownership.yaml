# expect: 30_service_output_ownership.yaml:6: key 'service.output_ownership': unknown ownership 'owned' (expected shared or exclusive)
service:
  groups:
    - id: gyro
      config: ../../../configs/groups/four_main.yaml
  output_ownership: owned
