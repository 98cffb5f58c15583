// Strategy 'imu_array' (docs/real-data.md): fault detection and isolation for groups
// of 3-axis MEMS units (and mixed groups), with online calibration of each unit's time offset,
// each channel's bias and the noise actually seen. The method lives in the core toolkit
// (fdi::UnitArrayMonitor, core/runtime/include/fdi/runtime/unit_array.hpp); this file maps it
// onto the plugin ABI: settings, the decision (a unit's channels committed together), the fused
// estimate, and report() of the calibration estimates.
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "fdi/plugin_params.hpp"
#include "fdi/plugin_sdk.h"
#include "fdi/runtime/unit_array.hpp"

namespace {

class ImuArray {
 public:
  fdi_sdk::Error initialize(const fdi_group_info& g) {
    const fdi_sdk::Params p(g);
    // the integrated disagreement's tolerance in the group's unit x s: an angle for gyros, a
    // velocity for accelerometers
    const bool accel = g.unit && std::string(g.unit) == "m_s2";
    const char* tolerance = accel ? "velocity_tolerance_m_s" : "angle_tolerance_deg";
    const char* other = accel ? "angle_tolerance_deg" : "velocity_tolerance_m_s";
    if (p.find(other))
      return fdi_sdk::setting_error(other, std::string("the group measures ") +
                                               (accel ? "specific force (m/s^2)" : "angular rate (deg/s)") + ": give " +
                                               tolerance);
    const std::set<std::string> allowed = {"calibration_s", "max_time_offset_s", "tracking_s", "retime_s",
                                           tolerance, "false_alarms_per_hour", "confirm_s", "margin",
                                           "stuck_epochs", "release_s", "noise_window_s", "noise_ratio", "windows_s"};
    for (std::size_t i = 0; i < g.n_params; ++i) {  // list items arrive as windows_s[0], windows_s[1], ...
      const std::string key = g.params[i].key;
      if (allowed.count(key.substr(0, key.find('[')))) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return fdi_sdk::setting_error(key, "unknown setting (this strategy takes " + list + ")");
    }
    fdi::ArraySettings s;
    s.unit = accel ? "m_s2" : "deg_s";
    if (auto e = p.number("calibration_s", s.calibration_s, 0.5, 3600, false); e.failed()) return e;
    if (auto e = p.number("max_time_offset_s", s.max_time_offset_s, 0, 5, false); e.failed()) return e;
    if (auto e = p.number("tracking_s", s.tracking_s, 1, 1e6, false); e.failed()) return e;
    if (auto e = p.number("retime_s", s.retime_s, 1, 1e6, false); e.failed()) return e;
    if (auto e = p.number(tolerance, s.integral_tolerance, 1e-6, 1e6, false); e.failed()) return e;
    if (auto e = p.number("false_alarms_per_hour", s.false_alarms_per_hour, 1e-12, 1e6, false); e.failed()) return e;
    if (auto e = p.number("confirm_s", s.confirm_s, 0, 60, false); e.failed()) return e;
    if (auto e = p.number("margin", s.margin, 1, 1e6, false); e.failed()) return e;
    if (auto e = p.number("release_s", s.release_s, 0, 3600, false); e.failed()) return e;
    if (auto e = p.number("noise_window_s", s.noise_window_s, 0.05, 3600, false); e.failed()) return e;
    if (auto e = p.number("noise_ratio", s.noise_ratio, 1.5, 1e9, false); e.failed()) return e;
    double stuck = s.stuck_epochs;
    if (auto e = p.number("stuck_epochs", stuck, 2, 1e6, false); e.failed()) return e;
    s.stuck_epochs = static_cast<int>(stuck);
    if (p.find("windows_s[0]")) {
      s.windows_s.clear();
      for (int i = 0; i < 16; ++i) {
        const std::string key = "windows_s[" + std::to_string(i) + "]";
        if (!p.find(key)) break;
        double w = 0;
        if (auto e = p.number(key, w, 1.0 / g.sample_rate_hz, 3600); e.failed()) return e;
        s.windows_s.push_back(w);
      }
    }
    const int n = static_cast<int>(g.n_main);
    if (g.n_helper > 0) return fdi_sdk::error("takes no helper: list every sensor as a main channel or a unit");
    fdi::MatrixX3 h(n, 3);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 3; ++j) h(i, j) = g.h_main[3 * i + j];
    std::vector<int> unit_of(static_cast<std::size_t>(n), -1);
    if (g.n_units > 0 && g.channel_unit)
      for (int i = 0; i < n; ++i) unit_of[static_cast<std::size_t>(i)] = g.channel_unit[i];
    try {
      monitor_ = std::make_unique<fdi::UnitArrayMonitor>(h, unit_of, g.sample_rate_hz, s);
    } catch (const std::exception& e) {
      return fdi_sdk::error(e.what());
    }
    return fdi_sdk::ok();
  }

  void reset() {
    if (monitor_) monitor_->reset();
  }

  void evaluate(const fdi_epoch& e, fdi_decision& d) {
    // raw samples: the calibration measures the real noise, the thesis's filters would smear
    // the time offsets it estimates
    const double* m = e.main_raw_deg_s ? e.main_raw_deg_s : e.main_deg_s;
    const fdi::ArrayDecision& r = monitor_->step(static_cast<long>(e.k), m, e.main_active);
    d.fault_detected = r.fault_detected ? 1 : 0;
    d.detection_statistic = r.statistic;
    d.detection_threshold = r.threshold;
    d.accused = r.accused;
    d.confirmations = r.confirmations;
    d.confidence = r.confidence;
    d.isolated = r.isolated;
    d.isolated_mask = r.isolated_mask;
    if (r.fault.channel >= 0) {
      d.fault.channel = r.fault.channel;
      d.fault.fault_class = static_cast<std::uint32_t>(r.fault.kind);
      d.fault.onset_k = r.fault.onset_k;
      d.fault.magnitude_deg_s = r.fault.magnitude;
    }
    d.has_estimate = r.has_estimate ? 1 : 0;
    for (int i = 0; i < 3; ++i) d.estimate_deg_s[i] = r.estimate_deg_s(i);
  }

  void report(fdi_report& out) {
    out.state = static_cast<std::uint32_t>(monitor_->state());
    entries_.clear();
    monitor_->report(entries_);
    for (const auto& en : entries_) fdi_sdk::add_entry(out, en.name.c_str(), en.unit, en.channel, en.value, en.sigma);
  }

 private:
  std::unique_ptr<fdi::UnitArrayMonitor> monitor_;
  std::vector<fdi::CalibrationEntry> entries_;
};

}  // namespace

FDI_DEFINE_PLUGIN_WITH_CAPS(ImuArray, "imu_array", FDI_CAP_OWNS_DETECTION)
