# One channel of a group in fdi_msgs/Health: a sensor axis.

# state
uint8 CHANNEL_OK=0
# accused by the isolation strategy, or rejected samples this epoch
uint8 CHANNEL_SUSPECT=1
# excluded from the estimate for good
uint8 CHANNEL_ISOLATED=2
# no valid sample within the timeout or deadline
uint8 CHANNEL_STALE=3

# reason_mask bits
uint32 REASON_TIMEOUT=1
uint32 REASON_DEADLINE_MISSED=2
uint32 REASON_NOT_ALIVE=4
uint32 REASON_NAN=8
uint32 REASON_INF=16
uint32 REASON_OUT_OF_RANGE=32
uint32 REASON_DUPLICATE=64
uint32 REASON_OUT_OF_ORDER=128
uint32 REASON_ACCUSED=256
uint32 REASON_ISOLATED=512
uint32 REASON_HELPER_FAULT=1024
uint32 REASON_WARMING_UP=2048
uint32 REASON_CONFLICTING_SOURCES=4096

# 0-based: mains first, then helper channels
uint16 channel_id
# "imu2 y" (unit and axis) or "sensor 3"
string name
uint8 state
uint32 reason_mask
# rejected samples of this channel since the start, all reasons
uint64 rejected_samples
# the last epoch accepted from it
uint64 last_epoch
