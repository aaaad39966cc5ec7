// Shaft work, copper loss and the regenerated share of one cycle.
#include "shuttle/planner/energy.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/cycle_samples.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Integrals of the positive and the negative part (as a magnitude) of a
// quantity linear from p0 to p1 over dt.
struct Parts {
  double positive = 0.0;
  double negative = 0.0;
};
Parts SplitLinear(double p0, double p1, double dt) {
  if (p0 >= 0.0 && p1 >= 0.0) return {0.5 * (p0 + p1) * dt, 0.0};
  if (p0 <= 0.0 && p1 <= 0.0) return {0.0, -0.5 * (p0 + p1) * dt};
  // One sign change at s = |p0| / (|p0| + |p1|) of the step.
  const double span = std::fabs(p0) + std::fabs(p1);
  const double pos = std::max(p0, p1), neg = std::min(p0, p1);
  return {0.5 * pos * pos / span * dt, 0.5 * neg * neg / span * dt};
}

}  // namespace

absl::Status EnergyOptions::Validate() const {
  if (!(std::isfinite(motor_constant_n_m_per_sqrt_w) && motor_constant_n_m_per_sqrt_w >= 1e-6 &&
        motor_constant_n_m_per_sqrt_w <= 1e6)) {
    return base::InvalidField("motor_constant_n_m_per_sqrt_w", motor_constant_n_m_per_sqrt_w,
                              "must be in [1e-6, 1e6] N m/sqrt(W)");
  }
  if (!(std::isfinite(regen_efficiency) && regen_efficiency >= 0.0 && regen_efficiency <= 1.0)) {
    return base::InvalidField("regen_efficiency", regen_efficiency, "must be in [0, 1]");
  }
  return absl::OkStatus();
}

absl::StatusOr<CycleEnergy> ComputeCycleEnergy(const SampledTrajectory& cycle,
                                               const EnergyOptions& options) {
  SHUTTLE_RETURN_IF_ERROR(options.Validate());
  SHUTTLE_RETURN_IF_ERROR(ValidateCycle(cycle));
  const Eigen::Index n = cycle.time_s.size();
  const double inv_km2 =
      1.0 / (options.motor_constant_n_m_per_sqrt_w * options.motor_constant_n_m_per_sqrt_w);
  const Eigen::ArrayXd speed = cycle.speed_rpm * (kTwoPi / 60.0);  // [rad/s]
  const Eigen::ArrayXd& torque = cycle.motor_torque_n_m;
  const Eigen::ArrayXd shaft = torque * speed;                              // [W]
  const Eigen::ArrayXd copper = torque.square() * inv_km2;                  // [W]
  const Eigen::ArrayXd electrical = shaft + copper;                         // [W]
  const Eigen::ArrayXd friction = (torque - cycle.net_torque_n_m) * speed;  // [W]

  CycleEnergy e;
  e.period_s = cycle.time_s[n - 1] - cycle.time_s[0];
  double drawn = 0.0, returned = 0.0;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    const double dt = cycle.time_s[k + 1] - cycle.time_s[k];
    const Parts m = SplitLinear(shaft[k], shaft[k + 1], dt);
    e.motoring_work_j += m.positive;
    e.regenerated_work_j += m.negative;
    const Parts el = SplitLinear(electrical[k], electrical[k + 1], dt);
    drawn += el.positive;
    returned += el.negative;
    e.copper_loss_j += 0.5 * (copper[k] + copper[k + 1]) * dt;
    e.friction_work_j += 0.5 * (friction[k] + friction[k + 1]) * dt;
  }
  e.net_mechanical_work_j = e.motoring_work_j - e.regenerated_work_j;
  e.electrical_input_j = drawn;
  e.electrical_returned_j = options.regen_efficiency * returned;
  e.net_electrical_j = e.electrical_input_j - e.electrical_returned_j;
  e.regenerated_share = drawn > 0.0 ? e.electrical_returned_j / drawn : 0.0;
  e.mechanical_regen_share =
      e.motoring_work_j > 0.0 ? e.regenerated_work_j / e.motoring_work_j : 0.0;
  e.mean_electrical_power_w = e.net_electrical_j / e.period_s;
  e.peak_mechanical_power_w = shaft.abs().maxCoeff();
  return e;
}

}  // namespace shuttle::planner
