// Max cycle rate for a stroke, stroke for a rate, vendor settings.
#include "shuttle/planner/servo_planner.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/root_finding.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// D_max at a quarter period, as motor angle [rad] (half the stroke).
QuarterResult Quarter(const TorqueEnvelope& env, const AccelerationProfile& profile,
                      const PlannerOptions& options, double cycle_hz) {
  const double quarter = 0.25 / cycle_hz;
  if (options.mode == PlannerMode::kPaper) return PaperQuarter(env, quarter, options.nodes / 4);
  return ExactQuarter(env, profile, quarter);
}

BindingConstraint BindingOf(const QuarterResult& q) {
  const double rpm = RadPerSToRpm(q.peak_speed_rad_s);
  if (q.reaches_speed_cap) {
    return {Limit::kSpeedCap, rpm, "the motor reaches its speed limit within the quarter period"};
  }
  if (q.leans_on_floor) {
    return {Limit::kTorqueFloor, rpm,
            "the motor curve minus friction falls below the model's torque floor; the floor, "
            "not the curve, sets the torque at speed"};
  }
  return {Limit::kTorqueEnvelope, rpm, "peak torque minus friction, all the way up"};
}

absl::StatusOr<ServoPlan> Finish(const StageModel& stage, const TorqueEnvelope& env,
                                 const ServoOptions& options, double cycle_hz,
                                 const QuarterResult& q) {
  ServoPlan plan;
  plan.cycle_hz = cycle_hz;
  plan.stroke_m = 2.0 * q.angle_rad * stage.MetresPerRadian();
  plan.peak_speed_rpm = RadPerSToRpm(q.peak_speed_rad_s);
  plan.reaches_speed_cap = q.reaches_speed_cap;
  plan.leans_on_torque_floor = q.leans_on_floor;
  plan.binding = BindingOf(q);

  VendorSettings& vs = plan.vendor_settings;
  vs.distance_counts = StrokeToCounts(stage, plan.stroke_m);
  vs.vel_limit_rpm = stage.motor.max_speed_rpm;
  // The paper's acceleration limit: the envelope at standstill over I_eff.
  vs.acc_limit_rpm_s = RadPerS2ToRpmPerS(env.DriveTorque(0.0) / env.inertia_kg_m2());
  vs.dwell_ms = options.dwell_ms;
  vs.move_done_delay_ms = options.move_done_delay_ms;
  vs.timing = options.timing;
  if (vs.distance_counts < 1) {
    return absl::InvalidArgumentError(absl::StrCat("stroke_m = ", plan.stroke_m,
                                                   ": shorter than one encoder count"));
  }
  plan.prediction = PredictVendorCycle(
      env, CountsToStroke(stage, vs.distance_counts) / stage.MetresPerRadian(), vs);
  return plan;
}

}  // namespace

absl::Status ServoOptions::Validate() const {
  SHUTTLE_RETURN_IF_ERROR(planner.Validate());
  SHUTTLE_RETURN_IF_ERROR(ValidateDelayMs("dwell_ms", dwell_ms));
  SHUTTLE_RETURN_IF_ERROR(ValidateDelayMs("move_done_delay_ms", move_done_delay_ms));
  return timing.Validate();
}

absl::Status ValidateStroke(const StageModel& stage, double stroke_m, const char* field) {
  if (!(std::isfinite(stroke_m) && stroke_m >= kMinStrokeM && stroke_m <= kMaxStrokeM)) {
    return absl::InvalidArgumentError(absl::StrCat(field, " = ", stroke_m, ": must be in [",
                                                   kMinStrokeM, ", ", kMaxStrokeM, "] m"));
  }
  if (stage.travel_m > 0.0 && stroke_m > stage.travel_m) {
    return absl::OutOfRangeError(absl::StrCat(field, " = ", stroke_m,
                                              ": past the stage travel of ", stage.travel_m, " m"));
  }
  return absl::OkStatus();
}

absl::Status ValidateCycleRate(double cycle_hz, const char* field) {
  if (std::isfinite(cycle_hz) && cycle_hz >= kMinCycleHz && cycle_hz <= kMaxCycleHz) {
    return absl::OkStatus();
  }
  return absl::InvalidArgumentError(absl::StrCat(field, " = ", cycle_hz, ": must be in [",
                                                 kMinCycleHz, ", ", kMaxCycleHz, "] Hz"));
}

absl::StatusOr<ServoPlan> PlanMaxRate(const StageModel& stage, double stroke_m,
                                      const ServoOptions& options) {
  SHUTTLE_RETURN_IF_ERROR(stage.Validate());
  SHUTTLE_RETURN_IF_ERROR(options.Validate());
  SHUTTLE_RETURN_IF_ERROR(ValidateStroke(stage, stroke_m, "stroke_m"));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, options.planner.envelope()));
  const AccelerationProfile profile(env.drive_acceleration(), env.speed_cap_rad_s());
  const double half_angle = 0.5 * stroke_m / stage.MetresPerRadian();

  // Closed form: the quarter period is the time to cover half the stroke.
  const double exact_hz = 0.25 / profile.TimeToAngle(half_angle);
  if (!(std::isfinite(exact_hz) && exact_hz > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "stroke_m = ", stroke_m, ": no finite max rate on this stage (the drive envelope gives ",
        env.DriveTorque(0.0), " N m at standstill)"));
  }
  double cycle_hz = exact_hz;
  if (options.planner.mode == PlannerMode::kPaper) {
    // D_max(f) falls monotonically with f: bracket the root around the exact
    // rate (the paper's stepping moves it by a few percent) and solve.
    const auto excess = [&](double f) {
      return Quarter(env, profile, options.planner, f).angle_rad - half_angle;
    };
    double lo = exact_hz / 1.25, hi = exact_hz * 1.25;
    for (int i = 0; i < 60 && excess(lo) < 0.0; ++i) lo /= 2.0;
    for (int i = 0; i < 60 && excess(hi) > 0.0; ++i) hi *= 2.0;
    SHUTTLE_ASSIGN_OR_RETURN(cycle_hz, SolveBracketed(excess, lo, hi, 1e-13));
  }
  if (!(cycle_hz <= kMaxCycleHz)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "stroke_m = ", stroke_m, ": so short that its max rate ", cycle_hz,
        " Hz is past the planner's bound of ", kMaxCycleHz, " Hz"));
  }
  return Finish(stage, env, options, cycle_hz, Quarter(env, profile, options.planner, cycle_hz));
}

absl::StatusOr<ServoPlan> PlanStrokeForRate(const StageModel& stage, double cycle_hz,
                                            const ServoOptions& options) {
  SHUTTLE_RETURN_IF_ERROR(stage.Validate());
  SHUTTLE_RETURN_IF_ERROR(options.Validate());
  SHUTTLE_RETURN_IF_ERROR(ValidateCycleRate(cycle_hz, "cycle_hz"));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, options.planner.envelope()));
  const AccelerationProfile profile(env.drive_acceleration(), env.speed_cap_rad_s());
  const QuarterResult q = Quarter(env, profile, options.planner, cycle_hz);
  const double stroke_m = 2.0 * q.angle_rad * stage.MetresPerRadian();
  if (stage.travel_m > 0.0 && stroke_m > stage.travel_m) {
    return absl::OutOfRangeError(absl::StrCat("cycle_hz = ", cycle_hz, ": its max stroke of ",
                                              stroke_m, " m is past the stage travel of ",
                                              stage.travel_m, " m"));
  }
  return Finish(stage, env, options, cycle_hz, q);
}

}  // namespace shuttle::planner
