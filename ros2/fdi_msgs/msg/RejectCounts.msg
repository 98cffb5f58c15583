# Samples a group rejected since the start, by reason (fdi_msgs/Health).
uint64 nan
uint64 inf
uint64 out_of_range
uint64 duplicate
uint64 out_of_order
# channel id not in this group
uint64 unknown_channel
# samples of groups this service does not run (service-wide)
uint64 unknown_group
# epochs processed with a channel missing
uint64 incomplete_epochs
# samples dropped because processing fell behind (service-wide)
uint64 queue_overrun
# samples of an epoch already received from another writer, with another value
uint64 conflicting
# samples whose payload did not decode (service-wide)
uint64 undecodable
