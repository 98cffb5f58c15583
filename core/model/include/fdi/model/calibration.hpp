#pragma once
// What a strategy that calibrates online reports about its estimates (imu_array: each unit's
// time offset, each channel's bias and noise, the units' relative scale and misalignment),
// each with its 1-sigma uncertainty. The plugin ABI's fdi_report and the IDL's Calibration
// are converted from it in one place each: the plugin host and the DDS shell.
#include <string>
#include <vector>

namespace fdi {

enum class CalibrationState {
  none,         // the strategy does not calibrate
  calibrating,  // collecting healthy data before the first test
  tracking,     // calibrated; following slow changes while healthy
  frozen,       // a fault is detected or isolated: estimates held
};
const char* to_string(CalibrationState s);

struct CalibrationEntry {
  std::string name;   // "time_offset_s", "bias_deg_s", "noise_sigma_deg_s", "scale", "misalignment_rad", ...
  int unit = -1;      // the unit it is about, or -1
  int channel = -1;   // the channel it is about, or -1
  double value = 0.0;
  double sigma = 0.0; // 1-sigma uncertainty of value (0: not known)
};

struct CalibrationReport {
  CalibrationState state = CalibrationState::none;
  long k = -1;  // the epoch the estimates are from
  std::vector<CalibrationEntry> entries;
};

}  // namespace fdi
