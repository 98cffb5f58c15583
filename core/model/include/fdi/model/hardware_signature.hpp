#pragma once
// What a group's hardware is, as far as its isolations are concerned, and where its 3-axis units
// sit among its channels: rules of the group model that the service's state store, its ingest
// and the fuzz harnesses share.
#include <cstdint>
#include <string>
#include <vector>

#include "fdi/model/group_model.hpp"

namespace fdi {

/// What a group's hardware is, as far as its isolations are concerned: main channels, the
/// geometry H (one row per main), helper count and axis. Two group configs with the same
/// signature may differ in strategy, its settings, filters or thresholds.
struct HardwareSignature {
  int mains = 0;
  int helpers = 0;
  std::vector<double> h;                 // row-major, mains x 3
  std::vector<double> helper_axis;       // 3 values, or none without helpers
  std::uint64_t hash() const;            // FNV-1a 64 of the canonical text
  std::string text() const;              // canonical text (what the hash is of)
};
HardwareSignature signature_of(const GroupModel& g);
/// What differs between two signatures, for a log line or a refusal ("" when they are the same).
std::string describe_difference(const HardwareSignature& was, const HardwareSignature& now);

/// Where a group's 3-axis units are among its channels: per unit (its index in the group's
/// units), the channel of its x axis (GroupModel's UnitSpec::first_channel; y and z follow).
using UnitLayout = std::vector<int>;

/// A group's UnitLayout, from its model (its units in the group file's order).
UnitLayout unit_layout_of(const GroupModel& group);

}  // namespace fdi
