#include "fdi/sim_config/trajectory_config.hpp"

#include <string>

namespace fdi::config {

Trajectory trajectory_from(const Node& t) {
  Trajectory tr;
  if (t.is_map()) {
    t.allow_only({"constant_deg_s", "constant_m_s2"});
    if (t.has("constant_deg_s") == t.has("constant_m_s2")) t.fail("give one of constant_deg_s or constant_m_s2");
    const std::string key = t.has("constant_deg_s") ? "constant_deg_s" : "constant_m_s2";
    const auto v = t.at(key).items();
    if (v.size() != 3) t.at(key).fail("expected [x, y, z]");
    tr.kind = Trajectory::Kind::constant;
    for (int i = 0; i < 3; ++i) tr.constant_deg_s(i) = v[static_cast<std::size_t>(i)].number();
  } else {
    const std::string k = t.text();
    if (k == "zero") tr.kind = Trajectory::Kind::zero;
    else if (k == "thesis_eq_4_1") tr.kind = Trajectory::Kind::thesis_eq_4_1;
    else t.fail("unknown trajectory '" + k + "' (expected zero, thesis_eq_4_1 or {constant_deg_s: [x, y, z]})");
  }
  return tr;
}

}  // namespace fdi::config
