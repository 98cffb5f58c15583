#include "fdi/model/calibration.hpp"

namespace fdi {

const char* to_string(CalibrationState s) {
  switch (s) {
    case CalibrationState::none: return "none";
    case CalibrationState::calibrating: return "calibrating";
    case CalibrationState::tracking: return "tracking";
    case CalibrationState::frozen: return "frozen";
  }
  return "?";
}

}  // namespace fdi
