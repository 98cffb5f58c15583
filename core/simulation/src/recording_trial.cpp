#include "fdi/simulation/recording_trial.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include "fdi/model/error.hpp"

namespace fdi {

const char* to_string(FaultTarget t) { return t == FaultTarget::unit ? "unit" : "axis"; }

std::string fault_mode_name(const RecordingFault& f) { return f.dropout ? "dropout" : to_string(f.spec.type); }

std::vector<int> fault_channels(const GroupModel& g, const RecordingFault& f) {
  if (f.unit < 0 || f.unit >= static_cast<int>(g.units.size()))
    throw ModelError("group '" + g.name + "': fault in unit " + std::to_string(f.unit + 1) + ", but the group has " +
                     std::to_string(g.units.size()) + " unit(s)");
  const int first = g.units[static_cast<std::size_t>(f.unit)].first_channel;
  if (f.target == FaultTarget::unit) return {first, first + 1, first + 2};
  if (f.axis < 0 || f.axis > 2) throw ModelError("fault axis " + std::to_string(f.axis) + " is not x, y or z (0..2)");
  return {first + f.axis};
}

void check_recording_fits(const GroupModel& g, const Recording& r) {
  auto bad = [&](const std::string& what) {
    throw ModelError("recording '" + r.name + "' cannot be replayed through group '" + g.name + "': " + what);
  };
  if (g.helper_count > 0) bad("the group has a helper channel, which a recording of units does not feed");
  if (g.single_axis_count() > 0) bad("the group has single-axis sensors, which a recording of units does not feed");
  for (const SensorSpec& s : g.sensors)
    if (s.unit != r.unit)
      bad("the recording holds " + std::string(r.unit == "m_s2" ? "specific force (m/s^2)" : "angular rate (deg/s)") +
          ", the group's sensors measure " + (s.unit == "m_s2" ? "specific force (m/s^2)" : "angular rate (deg/s)"));
  if (static_cast<int>(g.units.size()) != r.units)
    bad("the recording has " + std::to_string(r.units) + " unit(s), the group " + std::to_string(g.units.size()));
  // Clock tolerance only: an Xsens DOT ticks every 8333 us (120.0048 Hz) in a 120 Hz group.
  if (!(r.sample_rate_hz > 0.0) || std::abs(r.sample_rate_hz - g.sample_rate_hz) > 1e-3 * g.sample_rate_hz)
    bad("the recording is at " + std::to_string(r.sample_rate_hz) + " Hz, the group at " + std::to_string(g.sample_rate_hz) +
        " Hz (more than 0.1 % apart)");
  const auto cells = static_cast<std::size_t>(r.epochs) * static_cast<std::size_t>(r.units);
  if (r.epochs < 0 || r.rate_deg_s.size() != cells * 3 || r.present.size() != cells)
    bad("its rate and present arrays do not hold epochs x units samples");
}

RecordingFault draw_recording_fault(const RecordingFaultPlan& plan, int units, double duration_s, std::uint64_t run_seed) {
  Rng rng(derive_seed(run_seed, 0xD4A7ULL));
  // Always three draws in this order: a fixed unit or axis leaves the other draws unchanged.
  const double du = rng.uniform();
  const double da = rng.uniform();
  const double dt = rng.uniform();
  RecordingFault f;
  f.spec = plan.spec;
  f.dropout = plan.dropout;
  f.target = plan.target;
  f.unit = plan.unit >= 0 ? plan.unit : std::min(units - 1, static_cast<int>(du * units));
  f.axis = plan.target == FaultTarget::unit ? 0 : plan.axis >= 0 ? plan.axis : std::min(2, static_cast<int>(da * 3.0));
  const double lo = plan.onset_start_s;
  const double hi = duration_s - plan.onset_end_margin_s;
  if (!(hi >= lo))
    throw ModelError("a recording of " + std::to_string(duration_s) + " s is too short for an onset window from " +
                     std::to_string(plan.onset_start_s) + " s to " + std::to_string(plan.onset_end_margin_s) +
                     " s before its end");
  f.spec.onset_s = lo + dt * (hi - lo);
  return f;
}

RecordingOutcome run_recording_trial(const GroupModel& g, const Recording& rec, std::unique_ptr<IsolationStrategy> strategy,
                                     const std::optional<RecordingFault>& fault, std::uint64_t seed,
                                     const RecordingTrialOptions& opt) {
  check_recording_fits(g, rec);
  const int n = static_cast<int>(g.h.rows());
  const int units = rec.units;
  const double dt = g.dt_s();
  const long epochs = rec.epochs;

  // Everything the epoch loop touches is allocated here, once.
  std::vector<double> raw(static_cast<std::size_t>(n), 0.0);
  std::vector<double> clean(static_cast<std::size_t>(n), 0.0);
  std::vector<std::uint8_t> present(static_cast<std::size_t>(n), 0);
  std::vector<int> first(static_cast<std::size_t>(units));
  for (int u = 0; u < units; ++u) first[static_cast<std::size_t>(u)] = g.units[static_cast<std::size_t>(u)].first_channel;

  RecordingOutcome out;
  std::vector<int> target;
  std::vector<FaultInjector> injectors;
  long drop_from = LONG_MAX;
  long drop_to = LONG_MAX;
  if (fault) {
    target = fault_channels(g, *fault);
    validate_fault_spec(fault->spec);
    out.onset_k = onset_index(fault->spec.onset_s, dt);
    if (fault->dropout) {
      drop_from = out.onset_k;
      drop_to = fault->spec.duration_s > 0.0 ? onset_index(fault->spec.onset_s + fault->spec.duration_s, dt) : LONG_MAX;
    } else {
      injectors.reserve(target.size());
      for (int c : target) injectors.emplace_back(fault->spec, dt, derive_seed(seed, 0xFA17ULL, static_cast<std::uint64_t>(c)));
    }
  }

  FdiPipeline pipe(g, std::move(strategy));
  bool alarm_before = false;
  bool disabled_before = false;
  bool calibration_done = !opt.capture_calibration;
  std::size_t isolated_seen = 0;
  CalibrationReport report;

  long k = 0;
  for (; k < epochs; ++k) {
    for (int u = 0; u < units; ++u) {
      const double* v = rec.at(k, u);
      const std::uint8_t p = rec.has(k, u) ? 1 : 0;
      const int c0 = first[static_cast<std::size_t>(u)];
      for (int a = 0; a < 3; ++a) {
        const auto c = static_cast<std::size_t>(c0 + a);
        clean[c] = v[a];
        raw[c] = v[a];
        present[c] = p;
      }
    }
    // An injector sees only the samples that exist, so a held (stuck) value is the last one
    // the unit really gave; a dropped sample stays dropped under a fault.
    for (std::size_t i = 0; i < injectors.size(); ++i) {
      const auto c = static_cast<std::size_t>(target[i]);
      if (present[c]) raw[c] = injectors[i].apply(k, clean[c]);
    }
    if (k >= drop_from && k < drop_to)
      for (int c : target) {
        present[static_cast<std::size_t>(c)] = 0;
        raw[static_cast<std::size_t>(c)] = 0.0;
      }

    const PipelineOutput& o = pipe.step(k, raw.data(), nullptr, present.data());
    if (opt.on_epoch) opt.on_epoch(k, raw.data(), clean.data(), present.data(), o);
    if (!o.ready) continue;  // the alarm fields keep their last ready value

    if (o.alarm) {
      if (!alarm_before) ++out.alarms;
      if (out.alarm_k < 0) out.alarm_k = k;
    }
    alarm_before = o.alarm;

    if (!calibration_done) {
      if (!pipe.calibration(report)) {
        calibration_done = true;  // the strategy does not calibrate
      } else {
        out.has_calibration = true;
        out.calibration_k = k;
        calibration_done = report.state != CalibrationState::calibrating;
      }
    }

    if (o.strategy_disabled && !disabled_before) {
      out.strategy_error = true;
      out.error = o.strategy_error;
    }
    disabled_before = o.strategy_disabled;

    if (o.isolated.size() > isolated_seen) {
      ++out.isolations;
      if (out.isolate_k < 0) {
        out.isolate_k = k;
        out.first_isolated.assign(o.isolated.begin() + static_cast<long>(isolated_seen), o.isolated.end());
        std::sort(out.first_isolated.begin(), out.first_isolated.end());
      }
      isolated_seen = o.isolated.size();
    }
    if (opt.stop_at_first_isolation && fault && (out.isolate_k >= 0 || out.strategy_error)) {
      ++k;
      break;
    }
  }
  out.epochs = k;
  out.isolated = pipe.output().isolated;
  if (out.has_calibration) out.calibration = std::move(report);
  if (fault) {
    out.false_alarm = out.alarm_k >= 0 && out.alarm_k < out.onset_k;
    if (out.isolate_k >= 0) {
      out.correct = out.isolate_k >= out.onset_k && out.first_isolated == target;
      if (!out.correct && out.isolate_k >= out.onset_k)
        for (int c : out.first_isolated)
          if (std::find(target.begin(), target.end(), c) != target.end()) out.wrong_with_target = true;
    }
  }
  return out;
}

}  // namespace fdi
