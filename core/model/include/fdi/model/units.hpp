#pragma once
// Unit conversions. Quantities carry their unit in their name (rate_deg_s, sigma_deg_h, ...).
namespace fdi::units {
inline constexpr double kSecondsPerHour = 3600.0;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kStandardGravity_m_s2 = 9.80665;  // 1 g (CGPM 1901), for specific force given in g
inline constexpr double deg_h_to_deg_s(double v_deg_h) { return v_deg_h / kSecondsPerHour; }
inline constexpr double deg_to_rad(double v_deg) { return v_deg * kPi / 180.0; }
inline constexpr double rad_to_deg(double v_rad) { return v_rad * 180.0 / kPi; }
}  // namespace fdi::units
