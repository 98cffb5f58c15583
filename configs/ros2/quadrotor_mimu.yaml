# The quadrotor's four IMUs (configs/groups/quadrotor_mimu.yaml: Xsens DOT units, imu_array) read
# as a ROS 2 robot publishes them: each unit's driver on its own clock, sensor_msgs/msg/Imu on
# /imu1/data .. /imu4/data (DDS topics rt/imu1/data ..), header.stamp each sample's time; their
# angular_velocity is the gyro group quadrotor_mimu, their linear_acceleration the accelerometer
# group quadrotor_mimu_accel (configs/groups/quadrotor_mimu_accel.yaml). The service resamples
# every unit onto the groups' 120 Hz grid, and writes, beside the native fdi/* topics, each
# group's status on /diagnostics, its health and calibration on /fdi/<group>/health and
# /fdi/<group>/calibration (fdi_msgs), and the recovered rate and specific force on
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
      paired_accelerometers: quadrotor_mimu_accel  # its estimate: /fdi/quadrotor_mimu/imu's linear_acceleration
    - id: quadrotor_mimu_accel
      quantity: specific_force
      config: ../groups/quadrotor_mimu_accel.yaml
      ros2_imu:                # the same messages' linear_acceleration (one reader per topic)
        qos: sensor_data
        topics: {imu1: /imu1/data, imu2: /imu2/data, imu3: /imu3/data, imu4: /imu4/data}
      retiming: {max_gap_ms: 50, future_tolerance_ms: 1000}
  ros2:
    diagnostics: true        # /diagnostics: OK, WARN, ERROR (naming unit and axis), STALE
    imu: true                # /fdi/quadrotor_mimu/imu: the fault-tolerant rate, specific force and covariances
    health: true             # /fdi/<group>/health (fdi_msgs/msg/Health; TRANSIENT_LOCAL: a late joiner gets it at once)
    calibration: true        # /fdi/<group>/calibration (fdi_msgs/msg/Calibration)
    frame_id: base_link
