// fdi-monitor --json: one JSON object per received message, schema 1 (docs/service.md, "The
// monitor's JSON"): the IDL's field names, snake_case, "schema": 1 first; the monitor's own
// fields (type, received_ns, end_to_end_ns, from) keep theirs.
#include "json_output.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "fdi/dds/wire.hpp"
#include "fdi/model/reject_categories.hpp"

namespace fd = fdi::dds;

namespace fdi::monitor {

namespace {
/// A JSON number, or null for NaN/Inf (JSON has neither).
nlohmann::ordered_json jnum(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }
}  // namespace

std::string health_json(const fdi::msg::Health& h, std::int64_t rx_ns, const std::string& from) {
  nlohmann::ordered_json channels = nlohmann::ordered_json::array();
  for (const auto& c : h.channels())
    channels.push_back({{"channel_id", c.channel_id()}, {"state", fd::to_string(c.state())}, {"reason_mask", c.reason_mask()},
                        {"rejected_samples", c.rejected_samples()}, {"last_epoch", c.last_epoch()}});
  const auto& r = h.rejected();
  const auto& f = h.fault();
  // ordered_json: the fields in the order docs/service.md shows them
  nlohmann::ordered_json o;
  o["schema"] = kJsonSchema;
  o["type"] = "health";
  o["group_id"] = h.group_id().to_string();
  o["state"] = fd::to_string(h.state());
  o["message_seq"] = h.message_seq();
  o["timestamp_ns"] = h.timestamp_ns();
  o["received_ns"] = rx_ns;
  o["quantity"] = fd::to_string(h.quantity());
  o["statistic"] = jnum(h.statistic());
  o["threshold"] = jnum(h.threshold());
  o["can_detect"] = h.can_detect();
  o["isolated_channel"] = h.isolated_channel();
  o["isolated_channels"] = h.isolated_channels();
  o["isolation_delay_s"] = jnum(h.isolation_delay_s());
  o["detection_epoch"] = h.detection_epoch();
  o["last_epoch"] = h.last_epoch();
  o["strategy"] = h.strategy().to_string();
  o["strategy_disabled"] = h.strategy_disabled();
  o["strategy_error"] = h.strategy_error().to_string();
  o["gdop"] = jnum(h.gdop());
  o["channels"] = channels;
  nlohmann::ordered_json rejected;
#define FDI_JSON_REJECTED(name) rejected[#name] = r.name();
  FDI_SAMPLE_REJECT_CATEGORIES(FDI_JSON_REJECTED)  // the per-sample categories, then the other counts
#undef FDI_JSON_REJECTED
  rejected["unknown_group"] = r.unknown_group();
  rejected["incomplete_epochs"] = r.incomplete_epochs();
  rejected["queue_overrun"] = r.queue_overrun();
  rejected["undecodable"] = r.undecodable();
  o["rejected"] = rejected;
  nlohmann::ordered_json fault;
  fault["channel_id"] = f.channel_id();
  fault["fault_class"] = fd::to_string(f.fault_class());
  fault["onset_epoch"] = f.onset_epoch();
  fault["onset_timestamp_ns"] = f.onset_timestamp_ns();
  fault["magnitude"] = jnum(f.magnitude());
  fault["slope_per_s"] = jnum(f.slope_per_s());
  o["fault"] = fault;
  o["from"] = from;  // the writing participant's name (a service's config name): who owns the group now
  // replace: a string that is not valid UTF-8 (a foreign writer's group id) never throws
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string recovered_json(const fdi::msg::Recovered& m, std::int64_t rx_ns, const std::string& from) {
  nlohmann::ordered_json o;
  o["schema"] = kJsonSchema;
  o["type"] = "recovered";
  o["group_id"] = m.group_id().to_string();
  o["epoch"] = m.epoch();
  o["input_epoch"] = m.input_epoch();
  o["state"] = fd::to_string(m.state());
  o["quantity"] = fd::to_string(m.quantity());
  o["estimate"] = {jnum(m.estimate()[0]), jnum(m.estimate()[1]), jnum(m.estimate()[2])};
  o["channels_used_mask"] = m.channels_used_mask();
  o["gdop"] = jnum(m.gdop());
  o["source_timestamp_ns"] = m.source_timestamp_ns();
  o["timestamp_ns"] = m.timestamp_ns();
  o["latency_ns"] = m.latency_ns();
  o["end_to_end_ns"] = rx_ns - m.source_timestamp_ns();
  o["received_ns"] = rx_ns;
  o["from"] = from;
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string calibration_json(const fdi::msg::Calibration& c, std::int64_t rx_ns) {
  nlohmann::ordered_json items = nlohmann::ordered_json::array();
  for (const auto& i : c.items())
    items.push_back({{"name", i.name().to_string()}, {"unit_id", i.unit_id()}, {"channel_id", i.channel_id()},
                     {"value", jnum(i.value())}, {"sigma", jnum(i.sigma())}});
  nlohmann::ordered_json o;
  o["schema"] = kJsonSchema;
  o["type"] = "calibration";
  o["group_id"] = c.group_id().to_string();
  o["state"] = fd::to_string(c.state());
  o["epoch"] = c.epoch();
  o["timestamp_ns"] = c.timestamp_ns();
  o["received_ns"] = rx_ns;
  o["items"] = items;
  return o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace fdi::monitor
