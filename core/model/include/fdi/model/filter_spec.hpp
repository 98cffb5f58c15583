#pragma once
// The per-channel filter settings of a group (sec. 2.4): recursive median, then the
// triangular weighted moving average.

namespace fdi {

/// Largest median window the filters accept (their per-sample work stays on the stack).
inline constexpr int kMaxMedianWindow = 63;

struct FilterSpec {
  int median_window = 3;       // l
  double median_z_limit = 1.0; // z_lim
  int wma_half_width = 2;      // m
};

/// Throws ModelError for an even or non-positive window, negative z limit or half-width.
void validate_filter_spec(const FilterSpec& spec);

}  // namespace fdi
