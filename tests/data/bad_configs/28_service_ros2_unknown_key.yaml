# expect: 28_service_ros2_unknown_key.yaml:6: key 'service.ros2.diagnostic': unknown key
service:
  groups:
    - id: gyro
      config: ../../../configs/groups/four_main.yaml
  ros2: {diagnostic: true}
