#include "fdi/simulation/montecarlo.hpp"

#include <algorithm>
#include <cmath>

#include "fdi/runtime/detection.hpp"
#include "fdi/model/error.hpp"
#include "fdi/runtime/pipeline.hpp"

namespace fdi {

SensorArray make_helper_array(const GroupModel& g, double dt_s, std::uint64_t seed) {
  MatrixX3 hh(g.helper_count, 3);
  for (int i = 0; i < g.helper_count; ++i) hh.row(i) = g.helper_axis.transpose();
  return SensorArray(hh, std::vector<SensorSpec>(static_cast<std::size_t>(g.helper_count), g.helper_spec), dt_s, seed);
}

TrialOutcome run_detection_trial(const DetectionTrial& trial, std::uint64_t seed) {
  const GroupModel& g = trial.group;
  const double dt = g.dt_s();
  const int n = static_cast<int>(g.h.rows());
  const long epochs = std::lround(trial.duration_s / dt);

  SensorArray sensors(g.h, g.sensors, dt, seed);
  TrialOutcome out;
  out.onset_k = 0;
  if (trial.fault) {
    sensors.add_fault(*trial.fault, seed);
    out.onset_k = onset_index(trial.fault->onset_s, dt);
  }
  // The same streaming chain the service runs, without isolation (and without helpers, which
  // detection does not use).
  GroupModel mains_only = g;
  mains_only.helper_count = 0;
  mains_only.isolation = IsolationConfig{};
  FdiPipeline pipe(mains_only, nullptr);

  // Thresholds ascending, so that a new running maximum marks a prefix-free range.
  std::vector<std::size_t> order(trial.taus_deg_s.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return trial.taus_deg_s[a] < trial.taus_deg_s[b]; });
  out.first_alarm_k.assign(order.size(), -1);
  out.alarm_before_onset.assign(order.size(), false);
  std::size_t crossed_after = 0;  // thresholds (in ascending order) already crossed after onset
  double max_before = -1.0;
  double max_all = 0.0;

  std::vector<double> raw(static_cast<std::size_t>(n));
  const bool zero_truth = trial.trajectory.kind == Trajectory::Kind::zero;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (long k = 0; k < epochs; ++k) {
    const double t = static_cast<double>(k) * dt;
    sensors.sample(k, zero_truth ? zero : trial.trajectory.at(t), raw.data());
    const PipelineOutput& o = pipe.step(k, raw.data(), nullptr);
    if (!o.ready) continue;
    const double stat = o.statistic_deg_s;
    if (stat > max_all) max_all = stat;
    if (k < out.onset_k) {
      if (stat > max_before) max_before = stat;
      continue;
    }
    // First crossing after onset for every threshold below stat (eq. 3.4: stat > tau).
    while (crossed_after < order.size() && stat > trial.taus_deg_s[order[crossed_after]]) {
      out.first_alarm_k[order[crossed_after]] = k;
      ++crossed_after;
    }
  }
  for (std::size_t i = 0; i < order.size(); ++i)
    out.alarm_before_onset[i] = max_before > trial.taus_deg_s[i];
  out.max_statistic = max_all;
  return out;
}

namespace {
/// Wraps a borrowed strategy so that the pipeline can own "it" for one run.
class BorrowedStrategy final : public IsolationStrategy {
 public:
  explicit BorrowedStrategy(IsolationStrategy& s) : s_(s) {}
  bool evaluate(const IsolationEpoch& e, IsolationOutput& o, std::string& err) override { return s_.evaluate(e, o, err); }
  void reset() override { s_.reset(); }
  const std::string& name() const override { return s_.name(); }
  bool owns_detection() const override { return s_.owns_detection(); }

 private:
  IsolationStrategy& s_;
};
}  // namespace

IsolationOutcome run_isolation_trial(const IsolationTrial& trial, IsolationStrategy& strategy, std::uint64_t seed) {
  const GroupModel& g = trial.group;
  const double dt = g.dt_s();
  const long epochs = std::lround(trial.duration_s / dt);
  const int n_main = static_cast<int>(g.h.rows());
  const bool helper_fault = trial.fault.channel >= n_main;
  SensorArray mains(g.h, g.sensors, dt, seed);
  const int nh = g.helper_count;
  SensorArray helpers = make_helper_array(g, dt, derive_seed(seed, 0xA0C5ULL));
  if (helper_fault) {
    if (trial.fault.channel >= n_main + nh)
      throw ModelError("group '" + g.name + "': fault channel " + std::to_string(trial.fault.channel + 1) +
                       " beyond the mains and helpers");
    FaultSpec f = trial.fault;
    f.channel -= n_main;
    helpers.add_fault(f, seed);
  } else {
    mains.add_fault(trial.fault, seed);
  }
  strategy.reset();
  FdiPipeline pipe(g, std::make_unique<BorrowedStrategy>(strategy));
  IsolationOutcome out;
  out.onset_k = onset_index(trial.fault.onset_s, dt);
  std::vector<double> raw(static_cast<std::size_t>(g.h.rows()));
  std::vector<double> hraw(static_cast<std::size_t>(nh));
  const bool zero_truth = trial.trajectory.kind == Trajectory::Kind::zero;
  for (long k = 0; k < epochs; ++k) {
    const Eigen::Vector3d w = zero_truth ? Eigen::Vector3d::Zero() : trial.trajectory.at(static_cast<double>(k) * dt);
    mains.sample(k, w, raw.data());
    helpers.sample(k, w, hraw.data());
    const PipelineOutput& o = pipe.step(k, raw.data(), hraw.data());
    if (!o.ready) continue;
    if (out.detect_k < 0 && o.alarm) out.detect_k = k;
    auto keep_estimate = [&] {
      out.estimated_class = o.isolation.fault.kind;
      out.estimated_onset_k = o.isolation.fault.onset_k;
    };
    // cluster members excluded by the strategy (their bits cleared): the faulty one is a
    // helper report, any other a false exclusion
    if (o.isolation.members_excluded && nh > 1) {
      const std::uint64_t all = nh >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << nh) - 1;
      std::uint64_t out_mask = ~o.isolation.helper_good_mask & all;
      const bool faulty_out = helper_fault && ((out_mask >> (trial.fault.channel - n_main)) & 1U);
      if (helper_fault) out_mask &= ~(std::uint64_t{1} << (trial.fault.channel - n_main));
      out.members_falsely_excluded = out_mask != 0;
      if (faulty_out && out.helper_k < 0) out.helper_k = k;  // (the estimate is about channels, not members)
    }
    if (helper_fault && o.isolated_now == n_main) {
      if (out.helper_k < 0) {
        out.helper_k = k;  // reported; the run goes on to see what follows
        keep_estimate();
      }
      continue;
    }
    if (o.strategy_disabled && o.isolated_now < 0) {
      if (helper_fault && out.helper_k >= 0) break;  // a thesis strategy stops at a faulty helper
      out.strategy_error = true;
      out.error = o.strategy_error;
      break;
    }
    if (o.isolated_now >= 0) {
      out.isolate_k = k;
      out.isolated = o.isolated_now;
      keep_estimate();
      break;
    }
  }
  return out;
}

FaultClass expected_class(FaultType t) {
  switch (t) {
    case FaultType::step: return FaultClass::step;
    case FaultType::ramp: return FaultClass::ramp;
    case FaultType::stuck: return FaultClass::stuck;
    case FaultType::spike: return FaultClass::spike;
    case FaultType::erratic: return FaultClass::noise_increase;
    default: return FaultClass::none;
  }
}

IsolationSummary summarize_isolation(const IsolationTrial& trial, const std::vector<IsolationOutcome>& outcomes) {
  IsolationSummary s;
  const double dt = trial.group.dt_s();
  const FaultClass want = expected_class(trial.fault.type);
  auto estimate = [&](const IsolationOutcome& o) {
    if (o.estimated_class == FaultClass::none) return;
    ++s.estimated;
    if (o.estimated_class == want) ++s.class_correct;
    if (o.estimated_onset_k >= 0) s.onset_error_s.add(static_cast<double>(o.estimated_onset_k - o.onset_k) * dt);
  };
  for (const auto& o : outcomes) {
    ++s.runs;
    if (o.strategy_error) ++s.strategy_errors;
    if (o.members_falsely_excluded) ++s.member_false_exclusions;
    if (o.detect_k >= 0 && o.detect_k < o.onset_k) ++s.false_alarm_runs;
    if (trial.fault.channel >= trial.group.h.rows()) {  // helper health: reported, no main lost
      if (o.isolated >= 0) {
        ++s.wrong;
      } else if (o.helper_k >= o.onset_k) {
        ++s.correct;
        s.delay_s.add(detection_delay_s(o.helper_k, o.onset_k, dt));
        estimate(o);
      }
      continue;
    }
    if (o.isolated < 0) continue;
    if (o.isolated == trial.fault.channel && o.isolate_k >= o.onset_k) {
      ++s.correct;
      estimate(o);
      const double d = detection_delay_s(o.isolate_k, o.onset_k, dt);
      s.delay_s.add(d);
      if (trial.fault.type == FaultType::ramp) s.magnitude_at_isolation_deg_s.add(trial.fault.slope_deg_s2 * d);
    } else {
      ++s.wrong;
    }
  }
  if (s.runs > 0) {
    s.cp_correct = clopper_pearson(s.correct, s.runs);
    s.cp_wrong = clopper_pearson(s.wrong, s.runs);
    s.cp_false_alarm = clopper_pearson(s.false_alarm_runs, s.runs);
  }
  return s;
}

DetectionSummary summarize_detection(const DetectionTrial& trial, const std::vector<TrialOutcome>& outcomes,
                                     std::size_t tau_index) {
  DetectionSummary s;
  const double dt = trial.group.dt_s();
  for (const auto& o : outcomes) {
    ++s.runs;
    if (o.alarm_before_onset[tau_index]) ++s.pre_onset_alarms;
    const long k = o.first_alarm_k[tau_index];
    if (k < 0) continue;
    ++s.detections;
    if (trial.fault) {
      const double delay = detection_delay_s(k, o.onset_k, dt);
      s.delay_s.add(delay);
      if (trial.fault->type == FaultType::ramp) s.magnitude_at_detection_deg_s.add(trial.fault->slope_deg_s2 * delay);
    }
  }
  s.cp = s.runs > 0 ? clopper_pearson(s.detections, s.runs) : Interval{0.0, 0.0};
  return s;
}

}  // namespace fdi
