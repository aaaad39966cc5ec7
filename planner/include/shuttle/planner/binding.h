// What limited a result: every planner result names its binding constraint.
#pragma once

#include <string>

namespace shuttle::planner {

enum class Limit {
  kNone,               // nothing bound: the request was met as asked
  kTorqueEnvelope,     // the motor curve minus friction
  kTorqueFloor,        // the model's torque floor, not the motor curve, set the torque
  kSpeedCap,           // the motor's speed limit
  kAccelerationLimit,  // a commanded (vendor) acceleration limit
  kVelocityLimit,      // a commanded (vendor) velocity limit
  kThermal,            // RMS torque above the rated curve
  kTravel,             // the stage's travel
};

struct BindingConstraint {
  Limit limit = Limit::kNone;
  double at_speed_rpm = 0.0;  // [rpm] where it binds (the highest such speed)
  std::string detail;         // one sentence for people
};

const char* LimitName(Limit limit);

}  // namespace shuttle::planner
