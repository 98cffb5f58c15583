# A group's online calibration estimates: topic /fdi/<group id>/calibration (DDS topic
# rt/fdi/<group id>/calibration), once per second and on every change of state, for groups
# whose strategy calibrates (imu_array); RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1. Written only by
# the instance that owns the group. The same content as fdi::msg::Calibration on fdi/calibration.

# state
uint8 CALIBRATION_NONE=0
uint8 CALIBRATING=1
uint8 TRACKING=2
uint8 FROZEN=3

# stamp: when it was written; frame_id: the group id
std_msgs/Header header
string group_id
# the epoch the estimates are from
uint64 epoch
# CALIBRATING: collecting healthy data before the first test; TRACKING: calibrated, following
# slow changes; FROZEN: a fault is detected or isolated, estimates held
uint8 state
# the service instance that wrote it
string owner
CalibrationItem[] items
