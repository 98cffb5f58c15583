#pragma once
// Sensor-block geometry (sec. 2.3.4-2.3.5): H holds one unit input axis per row.
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

namespace fdi {

using MatrixX3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// eq. 2.45: the regular tetrahedron, rows = sensors 1..4, GDOP 1.5.
MatrixX3 tetrahedral();
/// n axes on a cone of half-angle alpha_I = atan(sqrt 2) (eq. 2.46), spaced 360/n deg.
MatrixX3 class_i_cone(int n);
/// One axis on the cone's symmetry axis, n-1 on a cone of alpha_II (eq. 2.47).
MatrixX3 class_ii_cone(int n);
/// x, y, z plus the skew axis (1,1,1)/sqrt 3 (GDOP ~ 1.581).
MatrixX3 orthogonal_plus_skew();
/// Unit vector from azimuth/elevation in degrees (elevation from the x-y plane).
Eigen::Vector3d axis_from_az_el_deg(double azimuth_deg, double elevation_deg);

/// Moore-Penrose pseudo-inverse (H^T H)^-1 H^T (appendix A.1); H must have full column rank.
Eigen::Matrix<double, 3, Eigen::Dynamic> pseudo_inverse(const MatrixX3& h);
/// GDOP = sqrt(tr((H^T H)^-1)).
double gdop(const MatrixX3& h);
/// WGDOP = sqrt(tr((H^T W H)^-1)), W = Cov[nu]^-1 given by its diagonal (per-channel weights).
double wgdop(const MatrixX3& h, const Eigen::VectorXd& weights);
/// Condition number (ratio of extreme singular values) of a matrix.
double condition_number(const Eigen::MatrixXd& m);

/// Absolute determinant below which three unit axes count as coplanar.
inline constexpr double kCoplanarDetTolerance = 1e-6;

/// Every triad {a < b < c} of n channels (0-based), in lexicographic order.
std::vector<std::array<int, 3>> triads_of(int n);
/// The 3 x 3 matrix made of rows t[0], t[1], t[2] of h.
Eigen::Matrix3d triad_matrix(const MatrixX3& h, const std::array<int, 3>& t);

/// Largest 2-norm condition number over every triad of h (rows taken 3 at a time).
double worst_triad_condition(const MatrixX3& h);

/// How much the helper's noise moves the triad-rule's agreement test (eq. 3.6): for h = [4
/// mains; helper axis], the largest |e(T) - e(U)| over candidates k (mains) and pairs of
/// triads T, U without k, where e(T) is the helper's column of H_T^-1 (0 if T has no helper).
/// A helper noise n moves the eq. 3.6 spread by up to gain * |n|.
double helper_noise_gain(const MatrixX3& h5);

enum class AxisCriterion {
  conditioning,  // minimise the worst triad condition number
  helper_noise,  // minimise helper_noise_gain: what a noisy helper (cluster) needs
};

/// The 5th axis that minimises the criterion for [mains; axis] (deterministic search: a
/// Fibonacci sphere, then local refinement). Returns a unit vector; *score = the criterion.
Eigen::Vector3d suggest_helper_axis(const MatrixX3& mains, double* score = nullptr,
                                    AxisCriterion criterion = AxisCriterion::conditioning);

struct GeometryProblem {
  std::vector<int> sensors;  // 1-based sensor numbers involved
  std::string message;
};
/// Every problem found: non-unit rows, rank deficiency, coplanar triads. Empty = valid.
std::vector<GeometryProblem> geometry_problems(const MatrixX3& h);
/// Throws ModelError naming the sensors of the first problem.
void validate_geometry(const MatrixX3& h);

}  // namespace fdi
