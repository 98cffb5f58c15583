# State of one sensor group of the FDI service (fault detection and isolation of redundant
# inertial sensors): topic /fdi/<group id>/health (DDS topic rt/fdi/<group id>/health), on every
# change of state and at each heartbeat; RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, so a late
# joiner gets the current state at once. Written only by the service instance that owns the
# group (hot standby). The same content as fdi::msg::Health on the native topic fdi/health
# (idl/fdi.idl, docs/wire-contract.md), with the channels' names beside their numbers.

# state
uint8 NOMINAL=0
uint8 FAULT_DETECTED=1
uint8 ISOLATED=2
uint8 DEGRADED=3
uint8 STALE=4

# quantity: the unit of statistic, threshold and fault.magnitude
uint8 ANGULAR_RATE_DEG_S=0
uint8 SPECIFIC_FORCE_M_S2=1

# stamp: when it was written; frame_id: the group id
std_msgs/Header header
string group_id
# increases with every Health of this group
uint64 message_seq
# NOMINAL: all healthy; FAULT_DETECTED: the detection test fired, isolation in progress;
# ISOLATED: a channel is isolated, the estimate recovered without it; DEGRADED: fewer channels
# than configured; STALE: not enough live channels to estimate
uint8 state
uint8 quantity
# the detection statistic and its threshold, in the unit the quantity gives
float64 statistic
float64 threshold
# 4 or more usable main channels remain
bool can_detect
# the most recent isolated channel, -1 if none
int16 isolated_channel
# every channel isolated so far, in order, and their names ("imu2 y": unit and axis; "sensor 3")
uint16[] isolated_channels
string[] isolated_channel_names
# detection to isolation of the last isolation, -1 if none
float64 isolation_delay_s
# epoch of the first alarm of the current or last fault, and the last epoch processed
uint64 detection_epoch
uint64 last_epoch
# the isolation plugin ("" none), and whether it was disabled and why
string strategy
bool strategy_disabled
string strategy_error
# the service instance that wrote it (its config's name)
string owner
ChannelStatus[] channels
RejectCounts rejected
# geometric dilution of precision of the channels now in the estimate
float64 gdop
# the current fault's estimate while FAULT_DETECTED, then the last one, until the next fault
FaultEstimate fault
