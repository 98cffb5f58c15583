#include "fdi/runtime/filters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/model/error.hpp"

namespace fdi {

namespace {
constexpr int kMaxWindow = kMaxMedianWindow;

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

inline double median3(double a, double b, double c) {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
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

RecursiveMedianFilter::RecursiveMedianFilter(int window, double z_limit)
    : window_(window), half_((window - 1) / 2), z_limit_(z_limit) {
  validate_filter_spec({window, z_limit, 0});
}

void RecursiveMedianFilter::reset() {
  past_count_ = 0;
  future_count_ = 0;
}

bool RecursiveMedianFilter::push(double x, double& out) {
  future_[static_cast<std::size_t>(future_count_++)] = x;
  if (future_count_ < half_ + 1) return false;
  const double centre = future_[0];
  double y = centre;
  if (window_ == 3 && past_count_ == 1) {
    // the thesis's l = 3: the same arithmetic as the general branch, without the sorts
    const double a = past_[0];
    const double c = future_[1];
    const double t = median3(a, centre, c);
    if (centre != t) {
      const double s = 1.483 * median3(std::abs(a - t), std::abs(centre - t), std::abs(c - t));
      if (s == 0.0 || std::abs(centre - t) / s > z_limit_) y = t;
    }
  } else if (past_count_ == half_ && half_ > 0) {
    // window = {y_{i-h}..y_{i-1}, x_i, ..., x_{i+h}}; T = its median, S = 1.483 MAD (eq. 2.52)
    double sorted[kMaxWindow];
    std::copy(past_.begin(), past_.begin() + half_, sorted);
    std::copy(future_.begin(), future_.begin() + half_ + 1, sorted + half_);
    double dev[kMaxWindow];
    insertion_sort(sorted, window_);
    const double t = sorted[half_];
    if (centre != t) {
      for (int j = 0; j < window_; ++j) dev[j] = std::abs(sorted[j] - t);
      insertion_sort(dev, window_);
      const double s = 1.483 * dev[half_];
      // eq. 2.53: replace only outliers, |z| > z_lim (S = 0 makes any deviation an outlier)
      if (s == 0.0 || std::abs(centre - t) / s > z_limit_) y = t;
    }
  }
  if (half_ > 0) {
    if (past_count_ == half_) {
      for (int j = 1; j < half_; ++j) past_[static_cast<std::size_t>(j - 1)] = past_[static_cast<std::size_t>(j)];
      past_[static_cast<std::size_t>(half_ - 1)] = y;
    } else {
      past_[static_cast<std::size_t>(past_count_++)] = y;
    }
  }
  for (int j = 1; j <= half_; ++j) future_[static_cast<std::size_t>(j - 1)] = future_[static_cast<std::size_t>(j)];
  --future_count_;
  out = y;
  return true;
}

TriangularMovingAverage::TriangularMovingAverage(int half_width) : m_(half_width) {
  validate_filter_spec({1, 0.0, half_width});
  const int len = 2 * m_ + 1;
  const double total = static_cast<double>((m_ + 1) * (m_ + 1));  // eq. 2.73
  w_.resize(static_cast<std::size_t>(len));
  for (int k = -m_; k <= m_; ++k) w_[static_cast<std::size_t>(k + m_)] = static_cast<double>(m_ + 1 - std::abs(k)) / total;  // eq. 2.72
  ring_.assign(static_cast<std::size_t>(2 * len), 0.0);  // each sample stored twice: the window is contiguous
}

void TriangularMovingAverage::reset() {
  std::fill(ring_.begin(), ring_.end(), 0.0);
  head_ = 0;
  count_ = 0;
}

bool TriangularMovingAverage::push(double x, double& out) {
  const int len = 2 * m_ + 1;
  ring_[static_cast<std::size_t>(head_)] = x;
  ring_[static_cast<std::size_t>(head_ + len)] = x;
  head_ = (head_ + 1 == len) ? 0 : head_ + 1;
  if (count_ < len) ++count_;
  if (count_ < len) return false;
  const double* window = &ring_[static_cast<std::size_t>(head_)];  // oldest first
  double acc = 0.0;
  for (int j = 0; j < len; ++j) acc += w_[static_cast<std::size_t>(j)] * window[j];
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
