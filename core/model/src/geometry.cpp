#include "fdi/model/geometry.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <array>

#include "fdi/model/error.hpp"
#include "fdi/model/units.hpp"

namespace fdi {

MatrixX3 tetrahedral() {
  MatrixX3 h(4, 3);
  const double s2 = std::sqrt(2.0);
  const double s6 = std::sqrt(6.0);
  const double s8 = std::sqrt(8.0);
  h << 0.0, 0.0, -1.0,               //
      s2 / 3.0, s6 / 3.0, 1.0 / 3.0,   //
      s2 / 3.0, -s6 / 3.0, 1.0 / 3.0,  //
      -s8 / 3.0, 0.0, 1.0 / 3.0;
  return h;
}

namespace {
Eigen::RowVector3d cone_axis(double half_angle_rad, double azimuth_rad) {
  return {std::sin(half_angle_rad) * std::cos(azimuth_rad),
          std::sin(half_angle_rad) * std::sin(azimuth_rad), std::cos(half_angle_rad)};
}
}  // namespace

MatrixX3 class_i_cone(int n) {
  if (n < 3) throw ModelError("class_i_cone needs n >= 3 sensors, got " + std::to_string(n));
  const double alpha = std::atan(std::sqrt(2.0));  // eq. 2.46
  MatrixX3 h(n, 3);
  for (int i = 0; i < n; ++i) h.row(i) = cone_axis(alpha, 2.0 * units::kPi * i / n);
  return h;
}

MatrixX3 class_ii_cone(int n) {
  if (n < 4) throw ModelError("class_ii_cone needs n >= 4 sensors, got " + std::to_string(n));
  const double alpha = std::acos(std::sqrt((n - 3.0) / (3.0 * (n - 1.0))));  // eq. 2.47
  MatrixX3 h(n, 3);
  h.row(0) << 0.0, 0.0, 1.0;
  for (int i = 1; i < n; ++i) h.row(i) = cone_axis(alpha, 2.0 * units::kPi * (i - 1) / (n - 1));
  return h;
}

MatrixX3 orthogonal_plus_skew() {
  MatrixX3 h(4, 3);
  const double c = 1.0 / std::sqrt(3.0);
  h << 1, 0, 0, 0, 1, 0, 0, 0, 1, c, c, c;
  return h;
}

Eigen::Vector3d axis_from_az_el_deg(double azimuth_deg, double elevation_deg) {
  const double az = units::deg_to_rad(azimuth_deg);
  const double el = units::deg_to_rad(elevation_deg);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

Eigen::Matrix<double, 3, Eigen::Dynamic> pseudo_inverse(const MatrixX3& h) {
  const Eigen::Matrix3d hth = h.transpose() * h;
  return hth.ldlt().solve(h.transpose());
}

double gdop(const MatrixX3& h) {
  const Eigen::Matrix3d hth = h.transpose() * h;
  return std::sqrt(hth.inverse().trace());
}

double wgdop(const MatrixX3& h, const Eigen::VectorXd& weights) {
  const Eigen::Matrix3d htwh = h.transpose() * weights.asDiagonal() * h;
  return std::sqrt(htwh.inverse().trace());
}

double condition_number(const Eigen::MatrixXd& m) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& s = svd.singularValues();
  if (s.size() == 0 || s(s.size() - 1) <= 0.0) return std::numeric_limits<double>::infinity();
  return s(0) / s(s.size() - 1);
}

std::vector<std::array<int, 3>> triads_of(int n) {
  std::vector<std::array<int, 3>> out;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) out.push_back({a, b, c});
  return out;
}

Eigen::Matrix3d triad_matrix(const MatrixX3& h, const std::array<int, 3>& t) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = h.row(t[static_cast<std::size_t>(r)]);
  return m;
}

double worst_triad_condition(const MatrixX3& h) {
  double worst = 0.0;
  for (const auto& t : triads_of(static_cast<int>(h.rows()))) worst = std::max(worst, condition_number(triad_matrix(h, t)));
  return worst;
}

double helper_noise_gain(const MatrixX3& h5) {
  if (h5.rows() != 5) throw ModelError("helper_noise_gain needs 4 mains + 1 helper");
  const auto triads = triads_of(5);
  std::vector<Eigen::Vector3d> e;
  for (const auto& t : triads) {
    const Eigen::Matrix3d inv = triad_matrix(h5, t).inverse();
    if (!std::isfinite(inv.norm())) return std::numeric_limits<double>::infinity();
    e.push_back(t[2] == 4 ? Eigen::Vector3d(inv.col(2)) : Eigen::Vector3d::Zero());  // the helper's column
  }
  double worst = 0.0;
  for (int k = 0; k < 4; ++k)
    for (std::size_t t = 0; t < triads.size(); ++t)
      for (std::size_t u = t + 1; u < triads.size(); ++u) {
        auto has = [&](std::size_t i) { return triads[i][0] == k || triads[i][1] == k || triads[i][2] == k; };
        if (has(t) || has(u)) continue;
        worst = std::max(worst, (e[t] - e[u]).norm());
      }
  return worst;
}

Eigen::Vector3d suggest_helper_axis(const MatrixX3& mains, double* worst_condition, AxisCriterion criterion) {
  MatrixX3 all(mains.rows() + 1, 3);
  all.topRows(mains.rows()) = mains;
  auto score = [&](const Eigen::Vector3d& a) {
    all.row(mains.rows()) = a.normalized().transpose();
    if (criterion == AxisCriterion::helper_noise) {
      const double c = worst_triad_condition(all);
      return std::isfinite(c) && c < 1e6 ? helper_noise_gain(all) : std::numeric_limits<double>::infinity();
    }
    return worst_triad_condition(all);
  };
  // Fibonacci points on the upper hemisphere (an axis and its opposite are equivalent)
  const int samples = 3000;
  const double golden = units::kPi * (3.0 - std::sqrt(5.0));
  Eigen::Vector3d best(0, 0, 1);
  double best_score = std::numeric_limits<double>::infinity();
  for (int i = 0; i < samples; ++i) {
    const double z = 1.0 - (i + 0.5) / samples;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d a(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const double sc = score(a);
    if (sc < best_score) {
      best_score = sc;
      best = a;
    }
  }
  // local refinement: coordinate steps that shrink
  for (double step = 0.02; step > 1e-7; step *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int d = 0; d < 3; ++d)
        for (double sgn : {-1.0, 1.0}) {
          Eigen::Vector3d a = best;
          a(d) += sgn * step;
          a.normalize();
          const double sc = score(a);
          if (sc < best_score - 1e-12) {
            best_score = sc;
            best = a;
            improved = true;
          }
        }
    }
  }
  if (best(2) < 0) best = -best;
  if (worst_condition) *worst_condition = best_score;
  return best.normalized();
}

std::vector<GeometryProblem> geometry_problems(const MatrixX3& h) {
  std::vector<GeometryProblem> problems;
  const int n = static_cast<int>(h.rows());
  if (n < 3) {
    problems.push_back({{}, "a sensor group needs at least 3 axes, got " + std::to_string(n)});
    return problems;
  }
  for (int i = 0; i < n; ++i) {
    const double norm = h.row(i).norm();
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-6) {
      std::ostringstream os;
      os << "sensor " << i + 1 << " axis has norm " << norm << "; direction cosines must form a unit vector";
      problems.push_back({{i + 1}, os.str()});
    }
  }
  if (!problems.empty()) return problems;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(h);
  if (svd.singularValues()(2) < 1e-9) {
    problems.push_back({{}, "H is rank-deficient (rank < 3): the axes do not span 3-D space"});
  }
  for (const auto& t : triads_of(n)) {
    const double det = std::abs(triad_matrix(h, t).determinant());
    if (det < kCoplanarDetTolerance) {
      std::ostringstream os;
      os << "sensors " << t[0] + 1 << ", " << t[1] + 1 << " and " << t[2] + 1
         << " are coplanar (|det| = " << det << "): that triad cannot estimate the vector";
      problems.push_back({{t[0] + 1, t[1] + 1, t[2] + 1}, os.str()});
    }
  }
  return problems;
}

void validate_geometry(const MatrixX3& h) {
  const auto problems = geometry_problems(h);
  if (!problems.empty()) throw ModelError(problems.front().message);
}

}  // namespace fdi
