# expect: 29_service_ros2_empty_frame.yaml:6: key 'service.ros2.frame_id': an empty frame id
service:
  groups:
    - id: gyro
      config: ../../../configs/groups/four_main.yaml
  ros2: {imu: true, frame_id: ""}
