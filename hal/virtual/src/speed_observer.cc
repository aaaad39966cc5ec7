// The model-driven alpha-beta speed observer.
#include "shuttle/hal/virtual/speed_observer.h"

#include <cmath>

#include "shuttle/planner/units.h"

namespace shuttle::hal::virtual_stage {

SpeedObserver::SpeedObserver(double dt_s, double bandwidth_hz, double inertia_kg_m2,
                             double coulomb_n_m, double viscous_n_m_s_per_rad)
    : dt_s_(dt_s),
      inv_inertia_(1.0 / inertia_kg_m2),
      coulomb_n_m_(coulomb_n_m),
      viscous_(viscous_n_m_s_per_rad) {
  // Critically damped alpha-beta filter: a double pole at theta.
  const double theta = std::exp(-planner::kTwoPi * bandwidth_hz * dt_s);
  alpha_ = 1.0 - theta * theta;
  beta_ = (1.0 - theta) * (1.0 - theta);
}

void SpeedObserver::Reset(double angle_rad) {
  angle_rad_ = angle_rad;
  speed_rad_s_ = 0.0;
}

void SpeedObserver::Update(double torque_n_m, double measured_rad) {
  // Coulomb friction smoothed over +/- 1 rad/s: no chatter at rest.
  const double friction = coulomb_n_m_ * std::tanh(speed_rad_s_) + viscous_ * speed_rad_s_;
  const double acc = (torque_n_m - friction) * inv_inertia_;
  const double predicted_angle = angle_rad_ + speed_rad_s_ * dt_s_ + 0.5 * acc * dt_s_ * dt_s_;
  const double predicted_speed = speed_rad_s_ + acc * dt_s_;
  const double residual = measured_rad - predicted_angle;
  angle_rad_ = predicted_angle + alpha_ * residual;
  speed_rad_s_ = predicted_speed + beta_ / dt_s_ * residual;
}

}  // namespace shuttle::hal::virtual_stage
