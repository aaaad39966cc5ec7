// A trajectory sampled on a uniform time grid, with the torques that drive it.
#pragma once

#include <Eigen/Core>

namespace shuttle::planner {

struct SampledTrajectory {
  Eigen::ArrayXd time_s;             // [s]
  Eigen::ArrayXd position_m;         // [m] platform position
  Eigen::ArrayXd velocity_m_s;       // [m/s]
  Eigen::ArrayXd acceleration_m_s2;  // [m/s^2]
  Eigen::ArrayXd net_torque_n_m;     // [N m] I_eff * angular acceleration
  Eigen::ArrayXd motor_torque_n_m;   // [N m] net torque plus friction: what the motor gives
  Eigen::ArrayXd speed_rpm;          // [rpm] signed motor speed

  // Resizes every column to `samples`.
  void Resize(Eigen::Index samples);
  Eigen::Index size() const { return time_s.size(); }
};

}  // namespace shuttle::planner
