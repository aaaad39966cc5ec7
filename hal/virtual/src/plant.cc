// Rigid-body dynamics with stick-slip friction, and the torque saturation.
#include "shuttle/hal/virtual/plant.h"

#include <algorithm>
#include <cmath>

namespace shuttle::hal::virtual_stage {

Plant::Plant(const PlantParameters& parameters)
    : parameters_(parameters), inv_inertia_(1.0 / parameters.inertia_kg_m2) {}

void Plant::Reset(double angle_rad) {
  angle_rad_ = angle_rad;
  speed_rad_s_ = 0.0;
}

void Plant::Step(double torque_n_m, double dt_s) {
  const double tc = parameters_.coulomb_n_m;
  const double b = parameters_.viscous_n_m_s_per_rad;
  const double w = speed_rad_s_;
  double w_next = 0.0;
  if (w == 0.0) {
    // Stuck unless the motor breaks the static friction.
    if (std::fabs(torque_n_m) > tc) {
      w_next = dt_s * (torque_n_m - std::copysign(tc, torque_n_m)) * inv_inertia_;
    }
  } else {
    const double acc = (torque_n_m - b * w - std::copysign(tc, w)) * inv_inertia_;
    w_next = w + dt_s * acc;
    if ((w_next > 0.0) != (w > 0.0)) {
      // Through zero within the step: the body stops there; what is left of
      // the step breaks away only if the motor overcomes static friction.
      const double to_zero = std::clamp(-w / acc, 0.0, dt_s);
      const double rest = dt_s - to_zero;
      w_next = 0.0;
      if (std::fabs(torque_n_m) > tc) {
        w_next = rest * (torque_n_m - std::copysign(tc, torque_n_m)) * inv_inertia_;
      }
    }
  }
  speed_rad_s_ = w_next;
  angle_rad_ += w_next * dt_s;  // semi-implicit: the new speed moves the body
}

double SaturateTorque(const planner::TorqueEnvelope& envelope, double demand_n_m,
                      double speed_rad_s, bool& saturated) {
  const double limit = envelope.MotorTorque(speed_rad_s);
  saturated = std::fabs(demand_n_m) > limit;
  return std::clamp(demand_n_m, -limit, limit);
}

}  // namespace shuttle::hal::virtual_stage
