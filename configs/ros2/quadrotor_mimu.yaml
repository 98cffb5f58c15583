# The quadrotor's four IMUs (configs/groups/quadrotor_mimu.yaml: Xsens DOT units, imu_array) read
# as a ROS 2 robot publishes them: each unit's driver on its own clock, sensor_msgs/msg/Imu on
# /imu1/data .. /imu4/data (DDS topics rt/imu1/data ..), header.stamp each sample's time. The
# service resamples every unit onto the group's 120 Hz grid, and writes, beside the native
# fdi/* topics, each group's status on /diagnostics and the recovered rate on
# /fdi/quadrotor_mimu/imu (docs/ros2.md). Run:
#   fdi-service --config configs/ros2/quadrotor_mimu.yaml --domain $ROS_DOMAIN_ID
service:
  name: fdi-service
  domain_id: 0               # ROS_DOMAIN_ID; --domain N overrides
  log_level: info
  heartbeat_ms: 1000
  deadline_ms: 500           # a unit silent this long is STALE
  alignment:
    # an epoch waits this long for a unit that has not delivered it yet: longer than the slowest
    # unit's delivery (a FIFO burst of N samples at rate r arrives (N - 1) / r after its first)
    timeout_ms: 200
  groups:
    - id: quadrotor_mimu
      quantity: angular_rate
      config: ../groups/quadrotor_mimu.yaml
      ros2_imu:
        qos: sensor_data     # what IMU drivers publish with (BEST_EFFORT); `default` for RELIABLE ones
        topics: {imu1: /imu1/data, imu2: /imu2/data, imu3: /imu3/data, imu4: /imu4/data}
      retiming:
        max_gap_ms: 50           # a unit silent longer than this is absent there (not interpolated)
        future_tolerance_ms: 1000  # a stamp further ahead of this host's clock is a bad sample
  ros2:
    diagnostics: true        # /diagnostics: OK, WARN, ERROR (naming unit and axis), STALE
    imu: true                # /fdi/quadrotor_mimu/imu: the fault-tolerant rate and its covariance
    frame_id: base_link
