#pragma once
// Per-channel filters of sec. 2.4, streaming: push one raw sample, maybe get one output.
// Each reports its delay in samples: the output emitted on push k belongs to sample k - delay.
#include <array>
#include <vector>

#include "fdi/model/filter_spec.hpp"

namespace fdi {

/// z-score of x against centre t and MAD-based scale (eq. 2.52-2.53) of a window.
/// Returns 0 when x == t, +inf when the scale is 0 and x != t.
double robust_z_score(double x, const double* window, int n);
/// Median of n values (copies; n small).
double median_of(const double* values, int n);
/// S = 1.483 * median |x_j - median(x)| (eq. 2.52).
double mad_scale(const double* values, int n);

/// Recursive median filter with z-score replacement (sec. 2.4.1.2): window l (odd),
/// centre x_i, T = median{y_{i-h}..y_{i-1}, x_i, x_{i+1}..x_{i+h}} with h = (l-1)/2 and the
/// past already filtered. x_i is replaced by T only if |x_i - T| / S > z_limit. The first h
/// samples have no filtered past and pass through. Delay h samples.
class RecursiveMedianFilter {
 public:
  RecursiveMedianFilter(int window, double z_limit);
  /// Returns true and sets out when an output is ready.
  bool push(double x, double& out);
  int delay_samples() const { return half_; }
  int window() const { return window_; }
  void reset();

 private:
  int window_;
  int half_;
  double z_limit_;
  // window = past_[0..h) (filtered y_{i-h}..y_{i-1}) followed by future_[0..h] (raw x_i..x_{i+h})
  std::array<double, kMaxMedianWindow / 2> past_{};
  std::array<double, kMaxMedianWindow / 2 + 1> future_{};
  int past_count_ = 0;
  int future_count_ = 0;
};

/// Triangular weighted moving average (sec. 2.4.2): half-width m, weights p_k = m + 1 - |k|
/// (eq. 2.72), sum (m+1)^2 (eq. 2.73). Delay m samples; first output after 2m + 1 inputs.
class TriangularMovingAverage {
 public:
  explicit TriangularMovingAverage(int half_width);
  bool push(double x, double& out);
  int delay_samples() const { return m_; }
  const std::vector<double>& weights() const { return w_; }  // normalised, length 2m+1
  void reset();

 private:
  int m_;
  std::vector<double> w_;
  std::vector<double> ring_;
  int head_ = 0;
  int count_ = 0;
};

/// Frequency response of the triangular average, eq. 2.74, at normalised frequency omega.
double triangular_response(int half_width, double omega_rad);

/// Median first, then the weighted average (sec. 2.4.3). Delay (l-1)/2 + m samples.
class ChannelFilter {
 public:
  explicit ChannelFilter(const FilterSpec& spec);
  bool push(double x, double& out);
  int delay_samples() const { return median_.delay_samples() + wma_.delay_samples(); }
  void reset();

 private:
  RecursiveMedianFilter median_;
  TriangularMovingAverage wma_;
};

}  // namespace fdi
