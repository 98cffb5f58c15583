#include "fdi/model/hardware_signature.hpp"

#include <cstdio>

#include "fdi/model/fnv1a.hpp"

namespace fdi {

namespace {
/// Exact text of a double (round-trips): %.17g, and -0 written as 0.
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v + 0.0);
  return buf;
}

std::string join(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}
}  // namespace

std::string HardwareSignature::text() const {
  std::string t = "mains " + std::to_string(mains) + "\nhelpers " + std::to_string(helpers) + "\nh";
  for (double x : h) t += " " + num(x);
  t += "\nhelper_axis";
  for (double x : helper_axis) t += " " + num(x);
  return t + "\n";
}

std::uint64_t HardwareSignature::hash() const {
  const std::string t = text();
  return fnv1a64(t.data(), t.size());
}

HardwareSignature signature_of(const GroupModel& g) {
  HardwareSignature s;
  s.mains = static_cast<int>(g.h.rows());
  s.helpers = g.helper_count;
  for (int r = 0; r < s.mains; ++r)
    for (int c = 0; c < 3; ++c) s.h.push_back(g.h(r, c));
  if (g.helper_count > 0)
    for (int c = 0; c < 3; ++c) s.helper_axis.push_back(g.helper_axis(c));
  return s;
}

std::string describe_difference(const HardwareSignature& was, const HardwareSignature& now) {
  std::vector<std::string> d;
  if (was.mains != now.mains) d.push_back("main channels " + std::to_string(was.mains) + " -> " + std::to_string(now.mains));
  if (was.helpers != now.helpers) d.push_back("helper channels " + std::to_string(was.helpers) + " -> " + std::to_string(now.helpers));
  if (was.mains == now.mains && was.h != now.h) {
    std::vector<std::string> rows;
    for (int r = 0; r < was.mains; ++r) {
      const auto u = static_cast<std::size_t>(3 * r);
      if (u + 2 < was.h.size() && u + 2 < now.h.size() &&
          (was.h[u] != now.h[u] || was.h[u + 1] != now.h[u + 1] || was.h[u + 2] != now.h[u + 2]))
        rows.push_back(std::to_string(r));
    }
    d.push_back("geometry (H) of channel_id " + join(rows, ", ") + " changed");
  }
  if (was.helpers == now.helpers && was.helpers > 0 && was.helper_axis != now.helper_axis) d.push_back("helper axis changed");
  if (d.empty() && was.text() != now.text()) d.push_back("hardware changed");
  return join(d, "; ");
}

UnitLayout unit_layout_of(const GroupModel& group) {
  UnitLayout l;
  for (const auto& u : group.units) l.push_back(u.first_channel);
  return l;
}

}  // namespace fdi
