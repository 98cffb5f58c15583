# fdi_msgs: a ROS 2 interface package (Humble, Jazzy). Not part of the project's own build: put
# this folder (or a link to it) in a ROS 2 workspace's src/ and `colcon build --packages-select
# fdi_msgs` (docs/ros2.md, "fdi_msgs"). The service itself writes these messages through its own
# type support (ros2/idl/ros2_msgs.idl), which the test ros2.idl_matches_rosidl checks against
# rosidl's conversion of msg/*.msg.
cmake_minimum_required(VERSION 3.8)
project(fdi_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/CalibrationItem.msg"
  "msg/Calibration.msg"
  "msg/ChannelStatus.msg"
  "msg/FaultEstimate.msg"
  "msg/Health.msg"
  "msg/RejectCounts.msg"
  DEPENDENCIES std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
