# One calibration estimate (fdi_msgs/Calibration).

# what it estimates, its unit in the name: "bias_deg_s", "noise_sigma_deg_s", "time_offset_s"
string name
# the unit (0-based) and channel (0-based) it is about, -1 if none
int16 unit_id
int16 channel_id
# in the unit its name gives, and its 1-sigma uncertainty (0: not known)
float64 value
float64 sigma
