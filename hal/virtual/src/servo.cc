// The PTOS position servo with acceleration and friction feedforward.
#include "shuttle/hal/virtual/servo.h"

#include <algorithm>
#include <cmath>

#include "shuttle/planner/units.h"

namespace shuttle::hal::virtual_stage {

PositionServo::PositionServo(const ServoPlantModel& model, double bandwidth_hz) : model_(model) {
  const double wn = planner::kTwoPi * bandwidth_hz;
  kv_ = 2.0 * wn;
  kp_ = wn * wn;  // = kv^2 / 4: critically damped
  SetCatchUpDeceleration(0.0);
}

void PositionServo::SetCatchUpDeceleration(double decel_rad_s2) {
  decel_ = decel_rad_s2;
  linear_zone_ = decel_rad_s2 > 0.0 ? 8.0 * decel_rad_s2 / (kv_ * kv_) : INFINITY;
}

double PositionServo::Friction(double speed_rad_s) const {
  return model_.coulomb_n_m * std::tanh(speed_rad_s) + model_.viscous_n_m_s_per_rad * speed_rad_s;
}

double PositionServo::Torque(double angle_rad, double speed_rad_s, double acc_rad_s2,
                             double measured_rad, double speed_estimate_rad_s) const {
  const double e = angle_rad - measured_rad;
  const double abs_e = std::fabs(e);
  // Speed correction from the position error: linear near the command, the
  // braking curve far from it.
  const double correction =
      abs_e <= linear_zone_
          ? (kp_ / kv_) * e
          : std::copysign(std::sqrt(2.0 * decel_ * abs_e) - 2.0 * decel_ / kv_, e);
  const double demand = speed_rad_s + correction;
  const double limit = model_.speed_limit_rad_s;
  const double speed_ref = std::clamp(demand, -limit, limit);
  // Feed the command's acceleration forward only while the speed demand is
  // the command's own (not clamped at the speed limit).
  const double acc_ff = speed_ref == demand ? acc_rad_s2 : 0.0;
  const double acc = acc_ff + kv_ * (speed_ref - speed_estimate_rad_s);
  return model_.inertia_kg_m2 * acc + Friction(speed_ref);
}

}  // namespace shuttle::hal::virtual_stage
