// Desired torque, decision point, real torque and real trajectory.
#include "shuttle/planner/full_planner.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Fills the torque and rpm columns from the kinematic ones.
void FillTorques(const TorqueEnvelope& env, double metres_per_rad, SampledTrajectory& traj) {
  const double to_rad = 1.0 / metres_per_rad;
  for (Eigen::Index k = 0; k < traj.size(); ++k) {
    const double w = traj.velocity_m_s[k] * to_rad;
    traj.net_torque_n_m[k] = env.inertia_kg_m2() * traj.acceleration_m_s2[k] * to_rad;
    traj.motor_torque_n_m[k] = traj.net_torque_n_m[k] + env.FrictionTorque(w);
    traj.speed_rpm[k] = RadPerSToRpm(w);
  }
}

// Caps a wanted net torque [N m] at motor speed w [rad/s]: paper mode caps
// symmetrically at +-T_eff(w); physical mode caps the motor torque at
// +-T_m'(w), so friction helps braking. Sets *capped when the cap binds.
double CapNetTorque(const TorqueEnvelope& env, PlannerMode mode, double w, double wanted,
                    bool* capped) {
  if (mode == PlannerMode::kPaper) {
    const double bound = env.DriveTorque(w);
    *capped = std::fabs(wanted) > bound;
    return std::clamp(wanted, -bound, bound);
  }
  const double friction = env.FrictionTorque(w);
  const double motor_bound = env.MotorTorque(w);
  const double motor = wanted + friction;
  *capped = std::fabs(motor) > motor_bound;
  return *capped ? std::copysign(motor_bound, motor) - friction : wanted;
}

// Integrates the real trajectory from the real net torque, on the desired grid.
void IntegrateReal(const TorqueEnvelope& env, double metres_per_rad, PlannerMode mode,
                   SampledTrajectory& real) {
  const double dt = real.time_s[1] - real.time_s[0];
  const double to_linear = metres_per_rad / env.inertia_kg_m2();  // N m -> m/s^2
  real.position_m[0] = 0.0;
  real.velocity_m_s[0] = 0.0;
  for (Eigen::Index k = 0; k + 1 < real.size(); ++k) {
    const double a0 = real.net_torque_n_m[k] * to_linear;
    const double v0 = real.velocity_m_s[k];
    double v1, x1;
    if (mode == PlannerMode::kPaper) {  // the paper's step, as for the max trajectory
      v1 = v0 + a0 * dt;
      x1 = real.position_m[k] + v0 * dt + 0.5 * (v1 - v0) * dt;
    } else {  // exact for an acceleration linear between nodes
      const double a1 = real.net_torque_n_m[k + 1] * to_linear;
      v1 = v0 + 0.5 * (a0 + a1) * dt;
      x1 = real.position_m[k] + v0 * dt + (2.0 * a0 + a1) * dt * dt / 6.0;
    }
    real.velocity_m_s[k + 1] = v1;
    real.position_m[k + 1] = x1;
  }
  for (Eigen::Index k = 0; k < real.size(); ++k) {
    const double w = real.velocity_m_s[k] / metres_per_rad;
    real.acceleration_m_s2[k] = real.net_torque_n_m[k] * to_linear;
    real.motor_torque_n_m[k] = real.net_torque_n_m[k] + env.FrictionTorque(w);
    real.speed_rpm[k] = RadPerSToRpm(w);
  }
}

// RMS over the cycle of a column sampled at nodes 0..N (the last closes it).
double CycleRms(const Eigen::ArrayXd& column) {
  const Eigen::Index n = column.size() - 1;
  return std::sqrt(column.head(n).square().mean());
}

}  // namespace

absl::Status FixedRateRequest::Validate(const StageModel& stage) const {
  SHUTTLE_RETURN_IF_ERROR(base::InField("profile", profile.Validate()));
  SHUTTLE_RETURN_IF_ERROR(base::InField("options", options.Validate()));
  SHUTTLE_RETURN_IF_ERROR(ValidateStroke(stage, stroke_m, "stroke_m"));
  return ValidateCycleRate(cycle_hz, "cycle_hz");
}

absl::StatusOr<FixedRatePlan> PlanFixedRate(const StageModel& stage,
                                            const FixedRateRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, request.options.envelope));
  return PlanFixedRate(stage, env, request);
}

absl::StatusOr<FixedRatePlan> PlanFixedRate(const StageModel& stage, const TorqueEnvelope& env,
                                            const FixedRateRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  const double r = stage.MetresPerRadian();
  const PlannerOptions& opt = request.options;

  FixedRatePlan plan;
  SampleProfile(request.profile, request.stroke_m, request.cycle_hz, opt.nodes, plan.desired);
  FillTorques(env, r, plan.desired);
  plan.desired_peak_rpm = RadPerSToRpm(
      ProfilePeakSpeed(request.profile, request.stroke_m, request.cycle_hz) / r);

  SampledTrajectory max_trajectory;
  const QuarterResult quarter = SampleMaxTrajectory(env, r, request.cycle_hz, opt, max_trajectory);
  plan.max_trajectory_peak_rpm = RadPerSToRpm(quarter.peak_speed_rad_s);
  plan.max_trajectory_stroke_m = 2.0 * quarter.angle_rad * r;

  if (plan.desired_peak_rpm > plan.max_trajectory_peak_rpm) {
    plan.branch = Branch::kMaxToReal;
    plan.branch_reason = absl::StrFormat(
        "desired peak %.1f rpm exceeds the max trajectory's %.1f rpm at %.4g Hz: the result "
        "is the max trajectory",
        plan.desired_peak_rpm, plan.max_trajectory_peak_rpm, request.cycle_hz);
    plan.real = std::move(max_trajectory);
    plan.leans_on_torque_floor = quarter.leans_on_floor;
  } else {
    plan.branch = Branch::kRealTorque;
    plan.branch_reason = absl::StrFormat(
        "desired peak %.1f rpm is within the max trajectory's %.1f rpm at %.4g Hz: the desired "
        "torque is capped on the envelope and integrated",
        plan.desired_peak_rpm, plan.max_trajectory_peak_rpm, request.cycle_hz);
    plan.real = plan.desired;
    for (Eigen::Index k = 0; k < plan.real.size(); ++k) {
      const double w = plan.desired.velocity_m_s[k] / r;  // the paper: speed from the profile
      const double wanted = plan.desired.net_torque_n_m[k];
      bool capped = false;
      plan.real.net_torque_n_m[k] = CapNetTorque(env, opt.mode, w, wanted, &capped);
      if (capped) {
        ++plan.capped_nodes;
        if (env.FloorActive(w)) plan.leans_on_torque_floor = true;
      }
    }
    IntegrateReal(env, r, opt.mode, plan.real);
  }

  const SampledTrajectory& real = plan.real;
  const Eigen::Index last = real.size() - 1;
  plan.achieved_stroke_m = real.position_m.maxCoeff();
  plan.end_position_drift_m = real.position_m[last] - real.position_m[0];
  plan.end_velocity_drift_m_s = real.velocity_m_s[last];
  plan.peak_rpm = real.speed_rpm.abs().maxCoeff();
  plan.peak_motor_torque_n_m = real.motor_torque_n_m.abs().maxCoeff();
  plan.rms_motor_torque_n_m = CycleRms(real.motor_torque_n_m);

  if (plan.branch == Branch::kMaxToReal) {
    plan.binding = {quarter.reaches_speed_cap ? Limit::kSpeedCap
                    : quarter.leans_on_floor  ? Limit::kTorqueFloor
                                              : Limit::kTorqueEnvelope,
                    plan.max_trajectory_peak_rpm,
                    "the desired profile is faster than the motor can drive at this rate"};
  } else if (plan.capped_nodes > 0) {
    plan.binding = {plan.leans_on_torque_floor ? Limit::kTorqueFloor : Limit::kTorqueEnvelope,
                    plan.desired_peak_rpm,
                    absl::StrCat("the envelope capped the desired torque at ", plan.capped_nodes,
                                 " of ", opt.nodes, " nodes")};
  } else {
    plan.binding = {Limit::kNone, 0.0, "the desired profile is inside the envelope"};
  }
  if (plan.leans_on_torque_floor) {
    plan.warnings.push_back(
        "the result leans on the model's torque floor: the motor curve minus friction is below "
        "it at some speeds used");
  }
  if (plan.peak_rpm > stage.motor.max_speed_rpm * (1 + 1e-9)) {
    plan.warnings.push_back(absl::StrFormat(
        "the result reaches %.1f rpm, past the motor's speed limit of %.1f rpm: the capped "
        "torque is integrated open loop and the method does not bound the speed",
        plan.peak_rpm, stage.motor.max_speed_rpm));
  }
  const double drift_tolerance_m = 1e-6 * request.stroke_m;
  if (std::fabs(plan.end_position_drift_m) > drift_tolerance_m ||
      std::fabs(plan.end_velocity_drift_m_s) * (1.0 / request.cycle_hz) > drift_tolerance_m) {
    plan.warnings.push_back(absl::StrFormat(
        "the result is not periodic: after one cycle it is %.3g mm from the start, moving at "
        "%.3g mm/s",
        1e3 * plan.end_position_drift_m, 1e3 * plan.end_velocity_drift_m_s));
  }
  return plan;
}

const char* BranchName(Branch branch) {
  return branch == Branch::kMaxToReal ? "max_to_real" : "real_torque";
}

}  // namespace shuttle::planner
