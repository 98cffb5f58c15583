#include "fdi/model/filter_spec.hpp"

#include <cmath>
#include <string>

#include "fdi/model/error.hpp"

namespace fdi {

void validate_filter_spec(const FilterSpec& f) {
  if (f.median_window < 1 || f.median_window % 2 == 0 || f.median_window > kMaxMedianWindow)
    throw ModelError("median window must be odd, between 1 and 63, got " + std::to_string(f.median_window));
  if (!std::isfinite(f.median_z_limit) || f.median_z_limit < 0.0)
    throw ModelError("median z-score limit must be >= 0");
  if (f.wma_half_width < 0 || f.wma_half_width > 1000)
    throw ModelError("moving-average half-width must be between 0 and 1000, got " +
                     std::to_string(f.wma_half_width));
}

}  // namespace fdi
