// Column storage for sampled trajectories.
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

void SampledTrajectory::Resize(Eigen::Index samples) {
  for (Eigen::ArrayXd* column : {&time_s, &position_m, &velocity_m_s, &acceleration_m_s2,
                                 &net_torque_n_m, &motor_torque_n_m, &speed_rpm}) {
    column->resize(samples);
  }
}

}  // namespace shuttle::planner
