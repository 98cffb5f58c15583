#include "fdi/config/wire_group.hpp"

#include <cctype>

namespace fdi::config {

const char* to_string(Quantity q) { return q == Quantity::angular_rate ? "angular_rate" : "specific_force"; }
const char* unit_of(Quantity q) { return q == Quantity::angular_rate ? "deg/s" : "m/s^2"; }

Quantity quantity_from(const Node& q) {
  const std::string v = q.text();
  if (v == "angular_rate") return Quantity::angular_rate;
  if (v == "specific_force") return Quantity::specific_force;
  q.fail("unknown quantity '" + v + "' (expected angular_rate or specific_force)");
}

Quantity quantity_of(const GroupModel& g) {
  const SensorSpec* s = !g.sensors.empty() ? &g.sensors.front() : g.helper_count > 0 ? &g.helper_spec : nullptr;
  return s && s->unit == "m_s2" ? Quantity::specific_force : Quantity::angular_rate;
}

void check_units(const GroupModel& g, Quantity q, const Node& where) {
  const std::string want = q == Quantity::angular_rate ? "deg_s" : "m_s2";
  auto bad = [&](const SensorSpec& s) { return s.unit != want; };
  bool mismatch = false;
  for (const auto& s : g.sensors) mismatch = mismatch || bad(s);
  if (g.helper_count > 0) mismatch = mismatch || bad(g.helper_spec);
  if (mismatch)
    where.fail(std::string("the group's sensor models are not in ") + unit_of(q) + " (quantity " + to_string(q) +
               "): a gyro model uses *_deg_h/*_deg_s keys, an accelerometer model *_m_s2 keys");
}

namespace {
bool group_id_char(char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; }
}  // namespace

bool is_group_id(const std::string& id) {
  if (id.empty() || id.size() > 31) return false;
  for (char ch : id)
    if (!group_id_char(ch)) return false;
  return true;
}

std::string group_id_from(const Node& c) {
  const std::string id = c.text();
  if (id.empty() || id.size() > 31) c.fail("a group id has 1 to 31 characters");
  for (char ch : id)
    if (!group_id_char(ch)) c.fail("a group id uses letters, digits, '_' and '-' only");
  return id;
}

}  // namespace fdi::config
