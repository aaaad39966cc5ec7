// Names of binding constraints, as used in the API and in reports.
#include "shuttle/planner/binding.h"

namespace shuttle::planner {

const char* LimitName(Limit limit) {
  switch (limit) {
    case Limit::kNone: return "none";
    case Limit::kTorqueEnvelope: return "torque_envelope";
    case Limit::kTorqueFloor: return "torque_floor";
    case Limit::kSpeedCap: return "speed_cap";
    case Limit::kAccelerationLimit: return "acceleration_limit";
    case Limit::kVelocityLimit: return "velocity_limit";
    case Limit::kThermal: return "thermal";
    case Limit::kTravel: return "travel";
  }
  return "unknown";
}

}  // namespace shuttle::planner
