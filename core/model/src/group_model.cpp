#include "fdi/model/group_model.hpp"

#include <cmath>
#include <string>

#include "fdi/model/error.hpp"

namespace fdi {

MatrixX3 GroupModel::h_with_helper() const {
  if (helper_count == 0) return h;
  MatrixX3 all(h.rows() + 1, 3);
  all.topRows(h.rows()) = h;
  all.row(h.rows()) = helper_axis.transpose();
  return all;
}


void validate_group(const GroupModel& g) {
  validate_geometry(g.h);
  if (g.helper_count > 0) {
    validate_sensor_spec(g.helper_spec);
    validate_geometry(g.h_with_helper());
  }
  if (static_cast<long>(g.sensors.size()) != g.h.rows())
    throw ModelError("group '" + g.name + "': " + std::to_string(g.sensors.size()) + " sensor specs for " +
                     std::to_string(g.h.rows()) + " axes");
  for (const auto& s : g.sensors) validate_sensor_spec(s);
  validate_filter_spec(g.filters);
  if (!(g.sample_rate_hz > 0.0) || !std::isfinite(g.sample_rate_hz))
    throw ModelError("group '" + g.name + "': sample rate must be > 0 Hz");
  if (g.h.rows() < 4) throw ModelError("group '" + g.name + "': detection needs at least 4 channels");
}

}  // namespace fdi
