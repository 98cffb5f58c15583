#pragma once
// Helpers shared by the files of UnitArrayMonitor (unit_array*.cpp); not part of the API.
#include <cstdint>
#include <limits>
#include <vector>

#include "fdi/model/geometry.hpp"

namespace fdi::unit_array_detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kOffsetStep = 0.25;  // time-offset grid [samples], refined by a parabola

/// Least squares on the rows of h whose bit is set in `use` (3 x n, zero columns elsewhere);
/// `ok` = false when those rows do not span 3 dimensions.
Eigen::MatrixXd masked_pinv(const MatrixX3& h, std::uint64_t use, bool& ok);

/// x at fractional position t (samples) of a sequence, linear interpolation; NaN outside.
double at_fraction(const std::vector<double>& x, double t);

/// The healthy history in time order: the last `count` epochs, per channel.
std::vector<std::vector<double>> ordered(const std::vector<std::vector<double>>& hist, long hist_count, long count);

/// A centred (2 half + 1)-sample mean of each channel's history; NaN spreads (a gap stays a gap).
std::vector<std::vector<double>> low_passed(const std::vector<std::vector<double>>& raw, long count, long half);

}  // namespace fdi::unit_array_detail
