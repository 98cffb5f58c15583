#pragma once
// The `trajectory:` value, shared by experiments and scenarios.
#include "fdi/config/reader.hpp"
#include "fdi/simulation/trajectory.hpp"

namespace fdi::config {

/// zero, thesis_eq_4_1, {constant_deg_s: [x, y, z]} or {constant_m_s2: [x, y, z]}.
Trajectory trajectory_from(const Node& t);

}  // namespace fdi::config
