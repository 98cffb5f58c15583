# False alarms on real flights (issue 14): the 27 horizontal paths of the quadrotor-mimu dataset
# (four Xsens DOT units on one plate, 120 Hz, data/quadrotor-mimu/README.md) and the raw DOT
# session, each replayed once as it was recorded through the imu_array strategy. Every alarm
# and every isolation here is false: nothing was injected.
experiment:
  name: real_quadrotor_false_alarm
  group: ../groups/quadrotor_mimu.yaml
  protocol: false_alarm
  seed: 1
  recording_format: ../recordings/quadrotor_mimu_paths.yaml   # for the plain entries below
  recordings:
    - ../../data/quadrotor-mimu/horizontal/path_*
    - {path: ../../data/quadrotor-mimu/raw, format: ../recordings/xsens_dot_raw.yaml}
