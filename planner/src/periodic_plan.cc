// The periodic fixed-rate plan: the profile scaled to the largest stroke the
// effective motor curve can drive at every node.
#include "shuttle/planner/periodic_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/planner_options.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Coarse steps of the amplitude scan before the bisection.
constexpr int kScanSteps = 64;
// Relative margin the torque-bound stroke keeps below the bisection's result.
constexpr double kAmplitudeMargin = 1e-12;

// The profile at a unit stroke, as motor speed and acceleration per metre of
// stroke: everything at a stroke D is D times these.
struct UnitProfile {
  Eigen::ArrayXd speed;  // [rad/s per m]
  Eigen::ArrayXd accel;  // [rad/s^2 per m]
};

// The largest |T_motor| / T_m'(|w|) over the nodes at stroke `d` [m], and the
// node where it is taken.
struct Utilisation {
  double value = 0.0;
  Eigen::Index node = 0;
};
Utilisation UtilisationAt(const TorqueEnvelope& env, const UnitProfile& unit, double d) {
  Utilisation u;
  for (Eigen::Index k = 0; k < unit.speed.size(); ++k) {
    const double w = unit.speed[k] * d;
    const double motor = env.inertia_kg_m2() * unit.accel[k] * d + env.FrictionTorque(w);
    const double bound = env.MotorTorque(w);
    const double ratio = bound > 0.0 ? std::fabs(motor) / bound : (motor != 0.0 ? kInf : 0.0);
    if (ratio > u.value) u = {ratio, k};
  }
  return u;
}

// Fills the torque and rpm columns of a sampled profile.
void FillTorques(const TorqueEnvelope& env, double metres_per_rad, SampledTrajectory& traj) {
  for (Eigen::Index k = 0; k < traj.size(); ++k) {
    const double w = traj.velocity_m_s[k] / metres_per_rad;
    traj.net_torque_n_m[k] = env.inertia_kg_m2() * traj.acceleration_m_s2[k] / metres_per_rad;
    traj.motor_torque_n_m[k] = traj.net_torque_n_m[k] + env.FrictionTorque(w);
    traj.speed_rpm[k] = RadPerSToRpm(w);
  }
}

}  // namespace

absl::Status PeriodicPlanRequest::Validate() const {
  SHUTTLE_RETURN_IF_ERROR(base::InField("profile", profile.Validate()));
  SHUTTLE_RETURN_IF_ERROR(ValidateCycleRate(cycle_hz, "cycle_hz"));
  return ValidateNodes(nodes, /*paper_steps=*/false);
}

absl::StatusOr<PeriodicPlan> PlanPeriodic(const StageModel& stage,
                                          const PeriodicPlanRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, request.envelope));
  return PlanPeriodic(stage, env, request);
}

absl::StatusOr<PeriodicPlan> PlanPeriodic(const StageModel& stage, const TorqueEnvelope& env,
                                          const PeriodicPlanRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(request.Validate());
  const double r = stage.MetresPerRadian();

  SampledTrajectory unit_samples;
  SampleProfile(request.profile, 1.0, request.cycle_hz, request.nodes, unit_samples);
  const UnitProfile unit{unit_samples.velocity_m_s / r, unit_samples.acceleration_m_s2 / r};

  PeriodicPlan plan;
  plan.cycle_hz = request.cycle_hz;
  // The profile's peak speed grows with the stroke: the cap bounds it.
  const double peak_per_m = ProfilePeakSpeed(request.profile, 1.0, request.cycle_hz) / r;
  plan.speed_cap_stroke_m = env.speed_cap_rad_s() / peak_per_m;
  const double travel = stage.travel_m > 0.0 ? stage.travel_m : kInf;
  const double d_hi = std::min({plan.speed_cap_stroke_m, travel, kMaxStrokeM});
  const auto feasible = [&](double d) { return UtilisationAt(env, unit, d).value <= 1.0; };

  double stroke = d_hi;
  double first_infeasible = d_hi;  // where the torque first fails, when it binds
  if (!feasible(d_hi)) {
    // Per node, feasibility is monotone in the stroke where the motor drives
    // the motion; where friction alone over-brakes it can come back at large
    // strokes. Scan first, so bisection starts from the first failure.
    double lo = 0.0, hi = d_hi;
    for (int i = 1; i <= kScanSteps; ++i) {
      const double d = d_hi * i / kScanSteps;
      if (!feasible(d)) {
        hi = d;
        break;
      }
      lo = d;
    }
    for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (feasible(mid) ? lo : hi) = mid;
    }
    // Back off by a hair: at a jump of the envelope (a curve that ends with
    // torque left) the bisection closes in on the jump itself, where one
    // rounding of a node's speed decides between the two sides.
    stroke = lo * (1.0 - kAmplitudeMargin);
    first_infeasible = hi;
  }
  if (!(stroke >= kMinStrokeM)) {
    return base::InvalidField(
        "cycle_hz", absl::StrFormat("%g", request.cycle_hz),
        absl::StrFormat("the largest feasible stroke of this profile at this rate is %.3g m, "
                        "below the planner's bound of %g m",
                        stroke, kMinStrokeM));
  }
  plan.stroke_m = stroke;
  SampleProfile(request.profile, stroke, request.cycle_hz, request.nodes, plan.trajectory);
  FillTorques(env, r, plan.trajectory);
  const SampledTrajectory& t = plan.trajectory;
  plan.peak_rpm = t.speed_rpm.abs().maxCoeff();
  plan.peak_motor_torque_n_m = t.motor_torque_n_m.abs().maxCoeff();
  plan.rms_motor_torque_n_m = std::sqrt(t.motor_torque_n_m.head(request.nodes).square().mean());
  plan.torque_utilisation = UtilisationAt(env, unit, stroke).value;
  // The binding node: the one that fails first just past the stroke.
  const Utilisation u = UtilisationAt(env, unit, first_infeasible);
  plan.binding_node = static_cast<int>(u.node);
  plan.binding_phase = static_cast<double>(u.node) / request.nodes;
  const double w_bind = std::fabs(unit.speed[u.node] * stroke);
  plan.leans_on_torque_floor = env.FloorActive(w_bind);

  if (stroke >= d_hi) {
    if (d_hi == plan.speed_cap_stroke_m) {
      plan.binding = {Limit::kSpeedCap, stage.motor.max_speed_rpm,
                      "the profile's peak speed reaches the motor's speed limit"};
    } else if (d_hi == travel) {
      plan.binding = {Limit::kTravel, plan.peak_rpm, "the stroke reaches the stage travel"};
    } else {
      plan.binding = {Limit::kNone, plan.peak_rpm, "the stroke reaches the planner's bound"};
    }
  } else {
    plan.binding = {
        plan.leans_on_torque_floor ? Limit::kTorqueFloor : Limit::kTorqueEnvelope,
        RadPerSToRpm(w_bind),
        absl::StrFormat("the motor torque meets the %s at node %d (phase %.4f)",
                        plan.leans_on_torque_floor ? "torque floor line" : "effective motor curve",
                        plan.binding_node, plan.binding_phase)};
  }
  return plan;
}

}  // namespace shuttle::planner
