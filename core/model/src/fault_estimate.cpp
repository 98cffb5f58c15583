#include "fdi/model/fault_estimate.hpp"

namespace fdi {

const char* to_string(FaultClass c) {
  switch (c) {
    case FaultClass::none: return "none";
    case FaultClass::step: return "step";
    case FaultClass::ramp: return "ramp";
    case FaultClass::stuck: return "stuck";
    case FaultClass::spike: return "spike";
    case FaultClass::noise_increase: return "noise_increase";
  }
  return "?";
}

}  // namespace fdi
