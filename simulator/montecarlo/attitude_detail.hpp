#pragma once
// What the files of the attitude study share (attitude_study.cpp: the runs; attitude_report.cpp:
// the tables; attitude_plots.cpp: the figures; attitude_commands.cpp: the command); not an API.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "attitude_study.hpp"
#include "fdi/simulation/attitude.hpp"

namespace fdi::mc::attitude_detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline std::string num(const char* f, double v) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
/// An angle (deg) with as many digits as it needs.
inline std::string deg(double v) { return num(std::abs(v) < 0.1 ? "%.3f" : std::abs(v) < 10.0 ? "%.2f" : "%.1f", v); }

inline double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
inline double max_of(const std::vector<double>& v) {
  double m = kNaN;
  for (double x : v)
    if (!std::isnan(x) && (std::isnan(m) || x > m)) m = x;
  return m;
}

inline const char* axis_name(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

/// The attitude of each estimator and of its clean twin, integrated from the onset.
class CostTracker {
 public:
  CostTracker(const GroupModel& g, int unit, std::vector<double> bias, std::vector<long> drop_n, double dt)
      : unit_(unit), bias_(std::move(bias)), drop_n_(std::move(drop_n)), all_(dt) {
    for (const auto& u : g.units) first_.push_back(u.first_channel);
    const std::size_t n = static_cast<std::size_t>(g.h.rows());
    held_raw_.assign(n, 0.0);
    held_clean_.assign(n, 0.0);
    if (bias_.empty()) bias_.assign(n, 0.0);
    for (int e = 0; e < kAttitudeEstimators; ++e) {
      faulty_.emplace_back(dt);
      clean_.emplace_back(dt);
    }
    for (std::size_t i = 0; i < drop_n_.size(); ++i) {
      drop_faulty_.emplace_back(dt);
      drop_clean_.emplace_back(dt);
    }
    drop_at_.assign(drop_n_.size(), Eigen::Quaterniond::Identity());
  }

  /// Every epoch before the onset: a unit without a sample later keeps its last value.
  void hold(const double* raw, const double* clean, const std::uint8_t* present) {
    for (std::size_t c = 0; c < held_raw_.size(); ++c)
      if (present[c]) {
        held_raw_[c] = raw[c];
        held_clean_[c] = clean[c];
      }
  }

  /// One epoch from the onset on: the channel values fed to the service (faulty), the same
  /// without the fault, the present flags, and the service's estimate in the faulty and in
  /// the fault-free replay.
  void step(const double* raw, const double* clean, const std::uint8_t* present, const Eigen::Vector3d& est,
            const Eigen::Vector3d& est_clean) {
    hold(raw, clean, present);
    const int u = unit_;
    const auto c0 = static_cast<std::size_t>(first_[static_cast<std::size_t>(u)]);
    faulty_[kFaultyUnit].step(Eigen::Vector3d(held_raw_[c0], held_raw_[c0 + 1], held_raw_[c0 + 2]));
    clean_[kFaultyUnit].step(Eigen::Vector3d(held_clean_[c0], held_clean_[c0 + 1], held_clean_[c0 + 2]));
    faulty_[kPlainMean].step(mean(raw, present, false, -1, last_mean_raw_));
    clean_[kPlainMean].step(mean(clean, present, false, -1, last_mean_clean_));
    faulty_[kService].step(est);
    clean_[kService].step(est_clean);
    if (!drop_n_.empty()) {
      const Eigen::Vector3d all_f = mean(raw, present, true, -1, last_corr_raw_);
      const Eigen::Vector3d all_c = mean(clean, present, true, -1, last_corr_clean_);
      Eigen::Vector3d rest_f, rest_c;
      bool rest = false;
      for (std::size_t i = 0; i < drop_n_.size(); ++i) {
        if (n_ < drop_n_[i]) {
          drop_faulty_[i].step(all_f);
          drop_clean_[i].step(all_c);
          continue;
        }
        if (!rest) {
          rest_f = mean(raw, present, true, u, last_rest_raw_);
          rest_c = mean(clean, present, true, u, last_rest_clean_);
          rest = true;
        }
        drop_faulty_[i].step(rest_f);
        drop_clean_[i].step(rest_c);
      }
      all_.step(all_c);
    }
    ++n_;
    for (std::size_t i = 0; i < drop_n_.size(); ++i)
      if (n_ == drop_n_[i]) drop_at_[i] = drop_clean_[i].attitude();
  }

  long steps() const { return n_; }
  double error_deg(int e) const {
    return attitude_angle_deg(clean_[static_cast<std::size_t>(e)].attitude(), faulty_[static_cast<std::size_t>(e)].attitude());
  }
  double drop_deg(std::size_t i) const { return attitude_angle_deg(drop_clean_[i].attitude(), drop_faulty_[i].attitude()); }
  double drop_vs_all_deg(std::size_t i) const { return attitude_angle_deg(all_.attitude(), drop_faulty_[i].attitude()); }

 private:
  /// Mean over the units that have a sample (bias-corrected or not, one unit left out or
  /// not); no unit at all: the last mean.
  Eigen::Vector3d mean(const double* v, const std::uint8_t* present, bool corrected, int skip, Eigen::Vector3d& last) const {
    for (int a = 0; a < 3; ++a) {
      double sum = 0.0;
      int count = 0;
      for (std::size_t u = 0; u < first_.size(); ++u) {
        if (static_cast<int>(u) == skip) continue;
        const auto c = static_cast<std::size_t>(first_[u] + a);
        if (!present[c]) continue;
        sum += corrected ? v[c] - bias_[c] : v[c];
        ++count;
      }
      if (count > 0) last(a) = sum / count;
    }
    return last;
  }

  int unit_;
  std::vector<int> first_;
  std::vector<double> bias_;
  std::vector<long> drop_n_;
  std::vector<double> held_raw_, held_clean_;
  Eigen::Vector3d last_mean_raw_ = Eigen::Vector3d::Zero(), last_mean_clean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_corr_raw_ = Eigen::Vector3d::Zero(), last_corr_clean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_rest_raw_ = Eigen::Vector3d::Zero(), last_rest_clean_ = Eigen::Vector3d::Zero();
  std::vector<AttitudeIntegrator> faulty_, clean_, drop_faulty_, drop_clean_;
  AttitudeIntegrator all_;  // the clean bias-corrected mean of every unit
  std::vector<Eigen::Quaterniond> drop_at_;
  long n_ = 0;

 public:
  /// How far the body turned from the onset to drop i (the clean twin's attitude then).
  double turned_before_drop_deg(std::size_t i) const {
    return attitude_angle_deg(Eigen::Quaterniond::Identity(), drop_at_[i]);
  }
};

/// A fault-free replay of a whole recording: the service's estimate at every epoch, the
/// calibration report, what it isolated.
struct CleanReplay {
  std::vector<Eigen::Vector3d> estimate;
  RecordingOutcome outcome;
};
CleanReplay replay_clean(const GroupModel& g, const Recording& rec, const StrategyFactory& factory, std::uint64_t seed);

// attitude_report.cpp, also for the plots
/// The runs of magnitude m.
std::vector<const AttitudeRun*> runs_of(const config::AttitudeStudy& s, const AttitudeResult& r, std::size_t m);
std::vector<double> errors_at(const std::vector<const AttitudeRun*>& runs, int e, long step);
/// The report times and the horizon, as steps and labels.
std::vector<std::pair<long, std::string>> report_steps(const config::AttitudeStudy& s, const AttitudeResult& r);

/// One replayed flight with a step (`attitude --figure`), per epoch from its start.
struct FlightTrace {
  const GroupModel* group = nullptr;
  const Recording* recording = nullptr;
  int unit = 0;                  // the faulty unit (0-based)
  std::string axis;              // x | y | z
  double magnitude_deg_s = 0.0;
  long onset_k = 0;
  RecordingOutcome outcome;      // the service's replay with the step
  std::vector<std::array<double, 4>> rate;  // the axis' rate of up to 4 units (NaN: no sample)
  std::vector<double> stat, thr, diff;      // statistic, threshold, faulty unit - the others' mean
  std::vector<std::array<double, kAttitudeEstimators>> err;  // attitude errors from the onset (NaN before)
};
/// The figure of one flight (gnuplot): rates, difference, statistic, attitude errors.
void plot_flight(const FlightTrace& t, const std::string& png);

}  // namespace fdi::mc::attitude_detail
