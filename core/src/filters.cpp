#include "fdi/filters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/error.hpp"

namespace fdi {

namespace {
constexpr int kMaxWindow = 63;  // keeps the per-sample work on the stack

void insertion_sort(double* v, int n) {
  for (int i = 1; i < n; ++i) {
    const double x = v[i];
    int j = i - 1;
    while (j >= 0 && v[j] > x) {
      v[j + 1] = v[j];
      --j;
    }
    v[j + 1] = x;
  }
}

double sorted_median(const double* v, int n) {
  return (n % 2 == 1) ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

double median_of(const double* values, int n) {
  double tmp[kMaxWindow];
  std::copy(values, values + n, tmp);
  insertion_sort(tmp, n);
  return sorted_median(tmp, n);
}

double mad_scale(const double* values, int n) {
  const double t = median_of(values, n);
  double dev[kMaxWindow];
  for (int i = 0; i < n; ++i) dev[i] = std::abs(values[i] - t);
  return 1.483 * median_of(dev, n);  // eq. 2.52
}

double robust_z_score(double x, const double* window, int n) {
  const double t = median_of(window, n);
  const double s = mad_scale(window, n);
  if (x == t) return 0.0;
  if (s == 0.0) return std::copysign(std::numeric_limits<double>::infinity(), x - t);
  return (x - t) / s;  // eq. 2.53
}

void validate_filter_spec(const FilterSpec& f) {
  if (f.median_window < 1 || f.median_window % 2 == 0 || f.median_window > kMaxWindow)
    throw ModelError("median window must be odd, between 1 and 63, got " + std::to_string(f.median_window));
  if (!std::isfinite(f.median_z_limit) || f.median_z_limit < 0.0)
    throw ModelError("median z-score limit must be >= 0");
  if (f.wma_half_width < 0 || f.wma_half_width > 1000)
    throw ModelError("moving-average half-width must be between 0 and 1000, got " +
                     std::to_string(f.wma_half_width));
}

RecursiveMedianFilter::RecursiveMedianFilter(int window, double z_limit)
    : window_(window), half_((window - 1) / 2), z_limit_(z_limit) {
  validate_filter_spec({window, z_limit, 0});
  past_.reserve(half_);
  future_.reserve(half_ + 1);
  scratch_.resize(window_);
}

void RecursiveMedianFilter::reset() {
  past_.clear();
  future_.clear();
  filled_ = 0;
}

bool RecursiveMedianFilter::push(double x, double& out) {
  future_.push_back(x);
  if (static_cast<int>(future_.size()) < half_ + 1) return false;
  const double centre = future_.front();
  double y = centre;
  if (static_cast<int>(past_.size()) == half_ && half_ > 0) {
    // window = {y_{i-h}..y_{i-1}, x_i, ..., x_{i+h}}
    std::copy(past_.begin(), past_.end(), scratch_.begin());
    std::copy(future_.begin(), future_.end(), scratch_.begin() + half_);
    const double z = robust_z_score(centre, scratch_.data(), window_);
    if (std::abs(z) > z_limit_) y = median_of(scratch_.data(), window_);
  }
  if (half_ > 0) {
    if (static_cast<int>(past_.size()) == half_) past_.erase(past_.begin());
    past_.push_back(y);
  }
  future_.erase(future_.begin());
  out = y;
  return true;
}

TriangularMovingAverage::TriangularMovingAverage(int half_width) : m_(half_width) {
  validate_filter_spec({1, 0.0, half_width});
  const int len = 2 * m_ + 1;
  const double total = static_cast<double>((m_ + 1) * (m_ + 1));  // eq. 2.73
  w_.resize(len);
  for (int k = -m_; k <= m_; ++k) w_[k + m_] = static_cast<double>(m_ + 1 - std::abs(k)) / total;  // eq. 2.72
  ring_.assign(len, 0.0);
}

void TriangularMovingAverage::reset() {
  std::fill(ring_.begin(), ring_.end(), 0.0);
  head_ = 0;
  count_ = 0;
}

bool TriangularMovingAverage::push(double x, double& out) {
  const int len = 2 * m_ + 1;
  ring_[head_] = x;
  head_ = (head_ + 1) % len;
  if (count_ < len) ++count_;
  if (count_ < len) return false;
  double acc = 0.0;
  int idx = head_;  // oldest sample
  for (int j = 0; j < len; ++j) {
    acc += w_[j] * ring_[idx];
    idx = (idx + 1 == len) ? 0 : idx + 1;
  }
  out = acc;
  return true;
}

double triangular_response(int m, double omega) {
  // eq. 2.74
  double acc = m + 1.0;
  for (int k = 1; k <= m; ++k) acc += 2.0 * (m + 1.0 - k) * std::cos(k * omega);
  return acc / ((m + 1.0) * (m + 1.0));
}

ChannelFilter::ChannelFilter(const FilterSpec& spec)
    : median_(spec.median_window, spec.median_z_limit), wma_(spec.wma_half_width) {}

bool ChannelFilter::push(double x, double& out) {
  double y = 0.0;
  if (!median_.push(x, y)) return false;
  return wma_.push(y, out);
}

void ChannelFilter::reset() {
  median_.reset();
  wma_.reset();
}

}  // namespace fdi
