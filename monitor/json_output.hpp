#pragma once
// fdi-monitor --json's lines: one JSON object per received message, schema 1, documented in
// docs/service.md ("The monitor's JSON"). Field names are the IDL's (idl/fdi.idl), snake_case,
// with "schema": 1 first in every line; the monitor's own fields: "type" (health, recovered,
// calibration), "received_ns" (its wall clock at reception), "end_to_end_ns" (received_ns -
// source_timestamp_ns) and "from" (the writing participant's name).
#include <cstdint>
#include <string>

#include "fdi.h"
#include "fdi/dds/wire.hpp"

namespace fdi::monitor {

using fdi::dds::kJsonSchema;  // the "schema" of every line

std::string health_json(const fdi::msg::Health& h, std::int64_t rx_ns, const std::string& from);
std::string recovered_json(const fdi::msg::Recovered& m, std::int64_t rx_ns, const std::string& from);
std::string calibration_json(const fdi::msg::Calibration& c, std::int64_t rx_ns);

}  // namespace fdi::monitor
