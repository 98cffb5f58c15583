#pragma once
// What a group entry of the service's config and of a scenario share: a wire id, the quantity
// and the group model in that quantity's unit.
#include <set>
#include <string>

#include "fdi/config/group_config.hpp"
#include "fdi/config/reader.hpp"
#include "fdi/model/group_model.hpp"

namespace fdi::config {

/// What a group measures; fixes the unit of its values on the wire.
enum class Quantity { angular_rate, specific_force };
const char* to_string(Quantity q);
const char* unit_of(Quantity q);  // "deg/s" or "m/s^2"

Quantity quantity_from(const Node& q);
/// 1 to 31 letters, digits, '_' or '-'.
std::string group_id_from(const Node& c);
/// Whether `id` is a group id as group_id_from accepts it (for ids that come from no config node).
bool is_group_id(const std::string& id);
/// What the group's sensor models measure: specific_force when they are written in m/s^2
/// (SensorSpec::unit "m_s2"), else angular_rate. For configs that name no quantity (experiments).
Quantity quantity_of(const GroupModel& g);
/// Fails at `where` unless the group's sensor models are written in the unit of `q`.
void check_units(const GroupModel& g, Quantity q, const Node& where);

/// Reads `id` (unique among `ids`), `quantity` and `config` of a group entry into g.id,
/// g.quantity and g.group; returns the `config` node.
template <class WireGroup>
Node wire_group_from(const Node& item, std::set<std::string>& ids, WireGroup& g) {
  const Node idc = item.at("id");
  g.id = group_id_from(idc);
  if (!ids.insert(g.id).second) idc.fail("duplicate group id '" + g.id + "'");
  if (auto q = item.opt("quantity")) g.quantity = quantity_from(*q);
  const Node cfg = item.at("config");
  g.group = group_ref(cfg);
  check_units(g.group, g.quantity, cfg);
  if (g.group.h.rows() + g.group.helper_count > 64) cfg.fail("a group has at most 64 channels on the wire");
  return cfg;
}

}  // namespace fdi::config
