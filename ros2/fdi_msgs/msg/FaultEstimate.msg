# What a fault looks like, as the isolation strategy estimates it (fdi_msgs/Health).

# fault_class
uint8 FAULT_NONE=0
uint8 FAULT_STEP=1
uint8 FAULT_RAMP=2
uint8 FAULT_STUCK=3
uint8 FAULT_SPIKE=4
uint8 FAULT_NOISE_INCREASE=5

# the channel it is about, -1 if none
int16 channel_id
uint8 fault_class
# the estimated first faulty epoch, and its time (nanoseconds since the Unix epoch)
uint64 onset_epoch
int64 onset_timestamp_ns
# in the group's unit (deg/s or m/s^2); FAULT_RAMP: its growth per second, else 0
float64 magnitude
float64 slope_per_s
