#include "fdi/sim_config/fault_config.hpp"

#include <cmath>
#include <cstring>
#include <set>

#include "fdi/model/error.hpp"

namespace fdi::config {

namespace {

const std::set<std::string>& fault_keys_for(FaultType t) {
  static const std::set<std::string> step{"magnitude_deg_s"}, ramp{"slope_deg_s2"}, none{},
      cyclic{"amplitude_deg_s", "frequency_hz"}, erratic{"sigma_deg_s", "correlation_time_s"},
      spike{"magnitude_deg_s", "spike_count", "spike_interval_s"},
      stuck_var{"sigma_deg_s", "sigma_growth_deg_s2"}, sat{"limit_deg_s", "gain_beyond"};
  switch (t) {
    case FaultType::step: return step;
    case FaultType::ramp: return ramp;
    case FaultType::stuck: return none;
    case FaultType::cyclic: return cyclic;
    case FaultType::erratic: return erratic;
    case FaultType::spike: return spike;
    case FaultType::stuck_variance: return stuck_var;
    case FaultType::saturation: return sat;
  }
  return none;
}

}  // namespace

std::string accel_key(const std::string& k) {
  auto ends = [&](const char* suf) {
    const std::size_t n = std::strlen(suf);
    return k.size() > n && k.compare(k.size() - n, n, suf) == 0;
  };
  if (ends("_deg_s2")) return k.substr(0, k.size() - 7) + "_m_s3";
  if (ends("_deg_s")) return k.substr(0, k.size() - 6) + "_m_s2";
  return std::string();
}

namespace {

// The gyro spelling of an accelerometer-unit key (the inverse of accel_key), or k itself.
std::string gyro_key(const std::string& k) {
  auto ends = [&](const char* suf) {
    const std::size_t n = std::strlen(suf);
    return k.size() > n && k.compare(k.size() - n, n, suf) == 0;
  };
  if (ends("_m_s3")) return k.substr(0, k.size() - 5) + "_deg_s2";
  if (ends("_m_s2")) return k.substr(0, k.size() - 5) + "_deg_s";
  return k;
}

}  // namespace

const std::set<std::string>& fault_parameter_keys(FaultType t) { return fault_keys_for(t); }

bool set_fault_parameter(FaultSpec& f, const std::string& any_key, double v) {
  const std::string key = gyro_key(any_key);
  if (key == "magnitude_deg_s") f.magnitude_deg_s = v;
  else if (key == "slope_deg_s2") f.slope_deg_s2 = v;
  else if (key == "amplitude_deg_s") f.amplitude_deg_s = v;
  else if (key == "frequency_hz") f.frequency_hz = v;
  else if (key == "sigma_deg_s") f.sigma_deg_s = v;
  else if (key == "correlation_time_s") f.correlation_time_s = v;
  else if (key == "sigma_growth_deg_s2") f.sigma_growth_deg_s2 = v;
  else if (key == "spike_count") f.spike_count = static_cast<int>(std::lround(v));
  else if (key == "spike_interval_s") f.spike_interval_s = v;
  else if (key == "limit_deg_s") f.limit_deg_s = v;
  else if (key == "gain_beyond") f.gain_beyond = v;
  else if (key == "onset_s") f.onset_s = v;
  else if (key == "duration_s") f.duration_s = v;
  else return false;
  return true;
}

FaultSpec fault_entry_from(const Node& f, int channels, double run_duration_s, const char* run_kind,
                           std::string* sweep_key, std::vector<double>* sweep_values) {
  f.require_map();
  const Node type_c = f.at("type");
  const auto type = fault_type_from_string(type_c.text());
  if (!type) type_c.fail("unknown fault type '" + type_c.text() +
                         "' (expected step, ramp, stuck, cyclic, erratic, spike, stuck_variance, saturation)");
  std::set<std::string> allowed{"type", "channel", "onset_s", "duration_s"};
  for (const auto& k : fault_keys_for(*type)) {
    allowed.insert(k);
    if (const std::string a = accel_key(k); !a.empty()) allowed.insert(a);
  }
  f.allow_only(allowed);
  FaultSpec spec;
  spec.type = *type;
  spec.channel = static_cast<int>(f.at("channel").integer(1, channels)) - 1;
  spec.onset_s = f.at("onset_s").non_negative();
  if (spec.onset_s >= run_duration_s)
    f.at("onset_s").fail(std::string("the onset must come before the end of the ") + run_kind + " (duration_s)");
  if (auto d = f.opt("duration_s")) spec.duration_s = d->non_negative();
  for (const auto& key : fault_keys_for(*type)) {
    auto v = f.opt(key);
    if (const std::string a = accel_key(key); !a.empty() && f.has(a)) {
      if (v) f.at(a).fail("give either " + key + " or " + a + ", not both");
      v = f.opt(a);
    }
    if (!v) continue;
    if (v->is_seq() && sweep_key) {
      if (!sweep_key->empty()) v->fail("only one fault parameter may be a list (already sweeping " + *sweep_key + ")");
      *sweep_key = key;
      *sweep_values = v->numbers();
      set_fault_parameter(spec, key, sweep_values->front());
    } else {
      set_fault_parameter(spec, key, v->number());
    }
  }
  try {
    validate_fault_spec(spec);
    if (sweep_key)
      for (double sv : *sweep_values) {
        FaultSpec probe = spec;
        set_fault_parameter(probe, *sweep_key, sv);
        validate_fault_spec(probe);
      }
  } catch (const ModelError& err) {
    f.fail(err.what());
  }
  return spec;
}

}  // namespace fdi::config
