#pragma once
// Fault entries, shared by the Monte Carlo experiments and the simulator's scenarios.
#include <set>
#include <string>
#include <vector>

#include "fdi/config/reader.hpp"
#include "fdi/simulation/faults.hpp"

namespace fdi::config {

/// One fault entry {type, channel (1-based), onset_s, duration_s, the mode's parameters}.
/// Parameters may be written with the accelerometer units (*_m_s2 for *_deg_s, *_m_s3 for
/// *_deg_s2). `run_kind` names the run in the onset error ("run", "scenario"). With
/// `sweep_key`, one parameter may be a list: its name and values go there and the spec holds
/// the first.
FaultSpec fault_entry_from(const Node& f, int channels, double run_duration_s, const char* run_kind,
                           std::string* sweep_key = nullptr, std::vector<double>* sweep_values = nullptr);

/// Sets one numeric fault parameter by its key name (either spelling: magnitude_deg_s or
/// magnitude_m_s2 set the same field, in the group's unit); false if the name is unknown.
bool set_fault_parameter(FaultSpec& fault, const std::string& key, double value);

/// The accelerometer spelling of a gyro-unit parameter key (magnitude_deg_s -> magnitude_m_s2,
/// slope_deg_s2 -> slope_m_s3), or "" when the key has no unit to respell (frequency_hz).
std::string accel_key(const std::string& gyro_key);

/// The parameter keys a fault mode takes (besides type, channel, onset_s, duration_s).
const std::set<std::string>& fault_parameter_keys(FaultType type);

}  // namespace fdi::config
