#include "fdi/plugin_host.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "fdi/paths.hpp"
#include "fdi/plugin_sdk.h"

namespace fdi {

static_assert(FDI_FAULT_NONE == static_cast<unsigned>(FaultClass::none) &&
                  FDI_FAULT_STEP == static_cast<unsigned>(FaultClass::step) &&
                  FDI_FAULT_RAMP == static_cast<unsigned>(FaultClass::ramp) &&
                  FDI_FAULT_STUCK == static_cast<unsigned>(FaultClass::stuck) &&
                  FDI_FAULT_SPIKE == static_cast<unsigned>(FaultClass::spike) &&
                  FDI_FAULT_NOISE_INCREASE == static_cast<unsigned>(FaultClass::noise_increase),
              "the ABI's fault classes and the core's must agree");
static_assert(FDI_CALIBRATION_NONE == static_cast<unsigned>(CalibrationState::none) &&
                  FDI_CALIBRATION_CALIBRATING == static_cast<unsigned>(CalibrationState::calibrating) &&
                  FDI_CALIBRATION_TRACKING == static_cast<unsigned>(CalibrationState::tracking) &&
                  FDI_CALIBRATION_FROZEN == static_cast<unsigned>(CalibrationState::frozen),
              "the ABI's calibration states and the core's must agree");

namespace fs = std::filesystem;

LoadedPlugin::LoadedPlugin(void* handle, const fdi_plugin_descriptor& d, std::string path)
    : handle_(handle), desc_(std::make_unique<fdi_plugin_descriptor>(d)), path_(std::move(path)), name_(d.name ? d.name : "") {}

LoadedPlugin::~LoadedPlugin() {
  if (handle_) dlclose(handle_);
}

std::string plugin_file_name(const std::string& name) { return "fdi_strategy_" + name + ".so"; }

std::vector<std::string> plugin_search_dirs() { return paths::plugin_dirs(); }

std::shared_ptr<LoadedPlugin> load_plugin_file(const std::string& path, const std::string& expected_name) {
  const std::string who = "plugin '" + (expected_name.empty() ? path : expected_name) + "' (" + path + ")";
  std::error_code ec;
  if (!fs::exists(path, ec)) throw PluginError(who + ": file not found");
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    throw PluginError(who + ": cannot load: " + (e ? e : "unknown dlopen error"));
  }
  dlerror();
  void* sym = dlsym(h, FDI_PLUGIN_ENTRY_SYMBOL);
  if (!sym) {
    dlclose(h);
    throw PluginError(who + ": symbol '" FDI_PLUGIN_ENTRY_SYMBOL "' missing: not an FDI strategy plugin");
  }
  using Entry = const fdi_plugin_descriptor* (*)();
  Entry entry = nullptr;
  static_assert(sizeof(entry) == sizeof(sym), "function and object pointers differ in size");
  std::memcpy(&entry, &sym, sizeof entry);
  const fdi_plugin_descriptor* d = entry();
  auto fail = [&](const std::string& msg) {
    dlclose(h);
    throw PluginError(who + ": " + msg);
  };
  if (!d) fail("entry point returned no descriptor");
  if (d->abi_major != FDI_PLUGIN_ABI_MAJOR)  // abi_major is the first field in every major
    fail("ABI mismatch: plugin built for ABI " + std::to_string(d->abi_major) + ", host speaks ABI " +
         std::to_string(FDI_PLUGIN_ABI_MAJOR) + "." + std::to_string(FDI_PLUGIN_ABI_MINOR) +
         "; rebuild the plugin against this SDK");
  if (d->struct_size < FDI_DESCRIPTOR_MIN_SIZE)
    fail("ABI mismatch: descriptor of " + std::to_string(d->struct_size) + " bytes, ABI " +
         std::to_string(FDI_PLUGIN_ABI_MAJOR) + " needs at least " + std::to_string(FDI_DESCRIPTOR_MIN_SIZE));
  // The fields this host knows; a newer minor's extra fields are not read, an older one's
  // missing fields stay zero.
  fdi_plugin_descriptor full;
  std::memset(&full, 0, sizeof full);
  std::memcpy(&full, d, std::min<std::size_t>(d->struct_size, sizeof full));
  if (!full.name || !full.create || !full.destroy || !full.initialize || !full.evaluate || !full.reset)
    fail("descriptor is incomplete (name, create, destroy, initialize, evaluate and reset are required)");
  if (!expected_name.empty() && expected_name != full.name)
    fail("file holds strategy '" + std::string(full.name) + "', not '" + expected_name + "'");
  return std::make_shared<LoadedPlugin>(h, full, path);
}

std::shared_ptr<LoadedPlugin> load_plugin(const std::string& name) {
  static std::mutex mu;
  static std::map<std::string, std::weak_ptr<LoadedPlugin>> cache;
  std::lock_guard<std::mutex> lock(mu);
  if (auto it = cache.find(name); it != cache.end())
    if (auto p = it->second.lock()) return p;
  std::string looked;
  for (const auto& dir : plugin_search_dirs()) {
    const std::string path = (fs::path(dir) / plugin_file_name(name)).string();
    std::error_code ec;
    if (fs::exists(path, ec)) {
      auto p = load_plugin_file(path, name);
      cache[name] = p;
      return p;
    }
    looked += (looked.empty() ? "" : ", ") + dir;
  }
  throw PluginError("plugin '" + name + "' (" + plugin_file_name(name) + "): file not found; searched " + looked +
                    " (set FDI_PLUGIN_PATH to add directories)");
}

PluginStrategy::PluginStrategy(std::shared_ptr<LoadedPlugin> plugin, const GroupModel& group)
    : plugin_(std::move(plugin)), n_main_(static_cast<int>(group.h.rows())) {
  const auto& d = plugin_->descriptor();
  const std::string who = "plugin '" + plugin_->name() + "' (" + plugin_->path() + ")";
  instance_ = d.create();
  if (!instance_) throw PluginError(who + ": create() failed");
  std::vector<double> h(static_cast<std::size_t>(3 * n_main_));
  std::vector<double> sig(static_cast<std::size_t>(n_main_));
  for (int i = 0; i < n_main_; ++i) {
    for (int j = 0; j < 3; ++j) h[static_cast<std::size_t>(3 * i + j)] = group.h(i, j);
    sig[static_cast<std::size_t>(i)] = group.sensors[static_cast<std::size_t>(i)].noise_sigma_deg_s;
  }
  const double axis[3] = {group.helper_axis(0), group.helper_axis(1), group.helper_axis(2)};
  std::vector<fdi_param> params;
  for (const auto& [k, v] : group.isolation.params) params.push_back({k.c_str(), v.c_str()});
  fdi_group_info info{};
  info.struct_size = sizeof info;
  info.group_name = group.name.c_str();
  info.unit = group.sensors.empty() ? nullptr : group.sensors.front().unit.c_str();
  info.n_main = static_cast<uint32_t>(n_main_);
  info.h_main = h.data();
  info.n_helper = static_cast<uint32_t>(group.helper_count);
  info.helper_axis = group.helper_count ? axis : nullptr;
  info.main_noise_sigma_deg_s = sig.data();
  info.helper_noise_sigma_deg_s = group.helper_spec.noise_sigma_deg_s;
  info.sample_rate_hz = group.sample_rate_hz;
  info.tau_deg_s = group.tau_deg_s;
  info.n_params = params.size();
  info.params = params.data();
  std::vector<int32_t> unit_of(group.channel_unit.begin(), group.channel_unit.end());
  std::vector<int32_t> axis_of(group.channel_axis.begin(), group.channel_axis.end());
  info.n_units = static_cast<uint32_t>(group.units.size());
  info.channel_unit = group.units.empty() ? nullptr : unit_of.data();
  info.channel_axis = group.units.empty() ? nullptr : axis_of.data();
  fdi_error err{};
  err.struct_size = sizeof err;
  if (d.initialize(instance_, &info, &err) != 0) {
    d.destroy(instance_);
    instance_ = nullptr;
    // An error about one of the settings points at that setting's line.
    const std::string key(err.key, strnlen(err.key, sizeof err.key));
    const std::string text(err.message, strnlen(err.message, sizeof err.message));
    const std::string msg = (key.empty() ? "" : "key '" + key + "': ") + (text.empty() ? "no message" : text);
    const std::string& at = key.empty() ? group.isolation.source : group.isolation.source_of(key);
    const std::string where = at.empty() ? "" : " (configured at " + at + ")";
    throw PluginError(who + ": initialize failed: " + msg + where, key);
  }
}

PluginStrategy::~PluginStrategy() {
  if (instance_) plugin_->descriptor().destroy(instance_);
}

bool PluginStrategy::evaluate(const IsolationEpoch& e, IsolationOutput& out, std::string& error) {
  fdi_epoch ep{};
  ep.struct_size = sizeof ep;
  ep.k = static_cast<uint64_t>(e.k);
  ep.main_deg_s = e.main;
  ep.main_active = e.active;
  ep.helper_deg_s = e.helper;
  ep.fault_detected = e.detected ? 1 : 0;
  ep.detection_statistic_deg_s = e.statistic_deg_s;
  ep.main_raw_deg_s = e.main_raw;
  ep.helper_raw_deg_s = e.helper_raw;
  fdi_decision d{};
  d.struct_size = sizeof d;
  d.accused = -1;
  d.isolated = -1;
  d.fault.channel = -1;
  d.fault.onset_k = -1;
  fdi_error err{};
  err.struct_size = sizeof err;
  if (plugin_->descriptor().evaluate(instance_, &ep, &d, &err) != 0) {
    const std::string text(err.message, strnlen(err.message, sizeof err.message));
    error = text.empty() ? "evaluate failed without a message" : text;
    return false;
  }
  if (d.isolated < -1 || d.isolated > n_main_ || d.accused < -1 || d.accused > n_main_ || d.fault.channel < -1 ||
      d.fault.channel > n_main_) {
    error = "returned channel out of range (accused " + std::to_string(d.accused) + ", isolated " +
            std::to_string(d.isolated) + ", fault estimate " + std::to_string(d.fault.channel) + ")";
    return false;
  }
  if (d.fault.fault_class > FDI_FAULT_NOISE_INCREASE) {
    error = "returned an unknown fault class " + std::to_string(d.fault.fault_class);
    return false;
  }
  out.accused = d.accused;
  out.isolated = d.isolated;
  out.confirmations = d.confirmations;
  out.confidence = d.confidence;
  out.helper_good_mask = d.helper_good_mask;
  out.helper_value_deg_s = d.helper_value_deg_s;
  out.helper_fault = (d.flags & FDI_DECISION_HELPER_FAULT) != 0;
  out.members_excluded = (d.flags & FDI_DECISION_MEMBERS_EXCLUDED) != 0;
  out.fault_detected = d.fault_detected != 0;
  out.statistic = d.detection_statistic;
  out.threshold = d.detection_threshold;
  out.fault.channel = d.fault.channel;
  out.fault.kind = static_cast<FaultClass>(d.fault.fault_class);
  out.fault.onset_k = static_cast<long>(d.fault.onset_k);
  out.fault.magnitude = d.fault.magnitude_deg_s;
  out.fault.slope_per_s = d.fault.slope_deg_s2;
  const std::uint64_t all = n_main_ >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n_main_) - 1;
  if ((d.isolated_mask & ~all) != 0 ||
      (d.isolated_mask != 0 && (d.isolated < 0 || (d.isolated_mask & (std::uint64_t{1} << d.isolated)) == 0 ||
                                (d.isolated_mask & ((std::uint64_t{1} << d.isolated) - 1)) != 0))) {
    error = "returned an isolated_mask that is not the mains' channels with `isolated` its lowest";
    return false;
  }
  out.isolated_mask = d.isolated_mask;
  out.has_estimate = d.has_estimate != 0;
  if (out.has_estimate) {
    out.estimate = Eigen::Vector3d(d.estimate_deg_s[0], d.estimate_deg_s[1], d.estimate_deg_s[2]);
    if (!out.estimate.allFinite()) {
      error = "returned a non-finite estimate";
      return false;
    }
  }
  return true;
}

bool PluginStrategy::report(CalibrationReport& out) {
  const auto& d = plugin_->descriptor();
  if (!d.report) return false;
  std::vector<fdi_report_entry> buf(256);  // called at a low rate (the service: once a second)
  fdi_report r{};
  r.struct_size = sizeof r;
  r.capacity = static_cast<uint32_t>(buf.size());
  r.entries = buf.data();
  if (d.report(instance_, &r) != 0) return false;
  out.state = r.state <= FDI_CALIBRATION_FROZEN ? static_cast<CalibrationState>(r.state) : CalibrationState::none;
  out.entries.clear();
  for (uint32_t i = 0; i < r.count && i < r.capacity; ++i) {
    const auto& e = buf[i];
    out.entries.push_back({std::string(e.name, strnlen(e.name, sizeof e.name)), e.unit, e.channel, e.value, e.sigma});
  }
  return true;
}

bool PluginStrategy::owns_detection() const { return (plugin_->descriptor().capabilities & FDI_CAP_OWNS_DETECTION) != 0; }

void PluginStrategy::reset() { plugin_->descriptor().reset(instance_); }

StrategyFactory make_strategy_factory(const GroupModel& group) {
  if (group.isolation.plugin.empty()) throw PluginError("group '" + group.name + "' names no isolation plugin");
  auto plugin = load_plugin(group.isolation.plugin);
  PluginStrategy probe(plugin, group);  // initialize once now, so that config errors surface at set-up
  return [plugin, group]() -> std::unique_ptr<IsolationStrategy> { return std::make_unique<PluginStrategy>(plugin, group); };
}

}  // namespace fdi
