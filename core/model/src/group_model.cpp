#include "fdi/model/group_model.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/SVD>

#include "fdi/model/error.hpp"

namespace fdi {

MatrixX3 GroupModel::h_with_helper() const {
  if (helper_count == 0) return h;
  MatrixX3 all(h.rows() + 1, 3);
  all.topRows(h.rows()) = h;
  all.row(h.rows()) = helper_axis.transpose();
  return all;
}


void GroupModel::add_unit(UnitSpec unit) {
  const auto n = h.rows();
  if (channel_unit.size() != static_cast<std::size_t>(n)) {  // the single-axis sensors before it
    channel_unit.assign(static_cast<std::size_t>(n), -1);
    channel_axis.assign(static_cast<std::size_t>(n), -1);
    for (std::size_t u = 0; u < units.size(); ++u)
      for (int a = 0; a < 3; ++a) {
        channel_unit[static_cast<std::size_t>(units[u].first_channel + a)] = static_cast<int>(u);
        channel_axis[static_cast<std::size_t>(units[u].first_channel + a)] = a;
      }
  }
  unit.first_channel = static_cast<int>(n);
  MatrixX3 grown(n + 3, 3);
  grown.topRows(n) = h;
  for (int a = 0; a < 3; ++a) {
    grown.row(n + a) = unit.body_from_unit.col(a).transpose();
    sensors.push_back(unit.axes[static_cast<std::size_t>(a)]);
    channel_unit.push_back(static_cast<int>(units.size()));
    channel_axis.push_back(a);
  }
  h = grown;
  units.push_back(std::move(unit));
}

std::string channel_label(const GroupModel& g, int c) {
  const auto u = static_cast<std::size_t>(c);
  if (c >= 0 && u < g.channel_unit.size() && g.channel_unit[u] >= 0)
    return g.units[static_cast<std::size_t>(g.channel_unit[u])].name + " " + "xyz"[g.channel_axis[u]];
  return "sensor " + std::to_string(c + 1);
}

std::string channel_name(const GroupModel& g, int c) {
  const auto u = static_cast<std::size_t>(c);
  const bool in_unit = c >= 0 && u < g.channel_unit.size() && g.channel_unit[u] >= 0;
  return in_unit ? "unit " + channel_label(g, c) : channel_label(g, c);
}

std::vector<GeometryProblem> isolability_problems(const MatrixX3& h, const std::vector<std::string>& names) {
  std::vector<GeometryProblem> out;
  const auto n = static_cast<int>(h.rows());
  auto label = [&](int i) { return static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)] : "channel " + std::to_string(i + 1); };
  for (int i = 0; i < n; ++i)
    if (std::abs(h.row(i).norm() - 1.0) > 1e-6) out.push_back({{i + 1}, label(i) + ": axis is not a unit vector"});
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(h, Eigen::ComputeFullU);
  const auto sv = svd.singularValues();
  if (n < 3 || sv(2) < 1e-6 * sv(0)) {
    out.push_back({{}, "the axes do not span 3 dimensions: no rate estimate"});
    return out;
  }
  if (n < 4) return out;
  // Left null space of H: the last n - 3 left singular vectors; signature of channel j = V e_j.
  const Eigen::MatrixXd v = svd.matrixU().rightCols(n - 3).transpose();
  for (int j = 0; j < n; ++j)
    if (v.col(j).norm() < 1e-6)
      out.push_back({{j + 1}, label(j) + ": a fault in it is not detectable (no other channel measures its axis)"});
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double ni = v.col(i).norm(), nj = v.col(j).norm();
      if (ni < 1e-6 || nj < 1e-6) continue;
      if (std::abs(v.col(i).dot(v.col(j))) / (ni * nj) > 1.0 - 1e-9)
        out.push_back({{i + 1, j + 1}, label(i) + " and " + label(j) + ": a fault in one cannot be told from a fault in the other"});
    }
  return out;
}

void validate_group(const GroupModel& g) {
  if (g.units.empty()) {
    validate_geometry(g.h);
  } else {
    std::vector<std::string> names;
    for (int i = 0; i < g.h.rows(); ++i) names.push_back(channel_name(g, i));
    const auto problems = isolability_problems(g.h, names);
    if (!problems.empty()) throw ModelError("group '" + g.name + "': " + problems.front().message);
    if (g.channel_unit.size() != static_cast<std::size_t>(g.h.rows()))
      throw ModelError("group '" + g.name + "': channel-to-unit map does not match the channels");
  }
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
