# False alarms of the accelerometers on real flights (issue 21 item 6): the 27 horizontal paths of
# the quadrotor-mimu dataset and the raw DOT session, each replayed once as it was recorded,
# reading each unit's Acc_X/Y/Z (specific_force_columns of the formats) through the imu_array
# strategy of ../groups/quadrotor_mimu_accel.yaml. Every alarm and every isolation here is false:
# nothing was injected. Another set of recordings of these formats runs by replacing the list.
experiment:
  name: real_quadrotor_accel_false_alarm
  group: ../groups/quadrotor_mimu_accel.yaml
  protocol: false_alarm
  seed: 1
  recording_format: ../recordings/quadrotor_mimu_paths.yaml   # for the plain entries below
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
