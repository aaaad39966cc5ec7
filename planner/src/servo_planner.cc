// Max cycle rate for a stroke, stroke for a rate, vendor settings.
#include "shuttle/planner/servo_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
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

// The one-way stroke [m] of a max-trajectory quarter.
double QuarterStrokeM(const StageModel& stage, const QuarterResult& q) {
  return 2.0 * q.angle_rad * stage.MetresPerRadian();
}

// The encoder counts of `stroke_m` [m]; a stroke that rounds to none is refused.
absl::StatusOr<int64_t> CountsOf(const StageModel& stage, double stroke_m) {
  const int64_t counts = StrokeToCounts(stage, stroke_m);
  if (counts < 1) {
    return base::InvalidField("stroke_m", stroke_m, "shorter than one encoder count");
  }
  return counts;
}

absl::StatusOr<ServoPlan> Finish(const StageModel& stage, const TorqueEnvelope& env,
                                 const ServoOptions& options, double cycle_hz,
                                 const QuarterResult& q) {
  ServoPlan plan;
  plan.cycle_hz = cycle_hz;
  plan.stroke_m = QuarterStrokeM(stage, q);
  plan.peak_speed_rpm = RadPerSToRpm(q.peak_speed_rad_s);
  plan.reaches_speed_cap = q.reaches_speed_cap;
  plan.leans_on_torque_floor = q.leans_on_floor;
  plan.binding = BindingOf(q);

  VendorSettings& vs = plan.vendor_settings;
  SHUTTLE_ASSIGN_OR_RETURN(vs.distance_counts, CountsOf(stage, plan.stroke_m));
  vs.vel_limit_rpm = stage.motor.max_speed_rpm;
  // The paper's acceleration limit: the envelope at standstill over I_eff.
  vs.acc_limit_rpm_s = RadPerS2ToRpmPerS(env.DriveTorque(0.0) / env.inertia_kg_m2());
  vs.dwell_ms = options.dwell_ms;
  vs.move_done_delay_ms = options.move_done_delay_ms;
  vs.timing = options.timing;
  vs = RoundForDrive(vs, stage.motor);  // predicted as the drive takes them
  plan.prediction = PredictVendorCycle(
      env, CountsToStroke(stage, vs.distance_counts) / stage.MetresPerRadian(), vs);
  return plan;
}

}  // namespace

absl::Status ServoOptions::Validate() const {
  SHUTTLE_RETURN_IF_ERROR(base::InField("planner", planner.Validate()));
  SHUTTLE_RETURN_IF_ERROR(ValidateDelayMs("dwell_ms", dwell_ms));
  SHUTTLE_RETURN_IF_ERROR(ValidateDelayMs("move_done_delay_ms", move_done_delay_ms));
  return base::InField("timing", timing.Validate());
}

absl::Status ValidateStroke(const StageModel& stage, double stroke_m, const char* field) {
  if (!(std::isfinite(stroke_m) && stroke_m >= kMinStrokeM && stroke_m <= kMaxStrokeM)) {
    return base::InvalidField(field, stroke_m,
                              absl::StrCat("must be in [", kMinStrokeM, ", ", kMaxStrokeM, "] m"));
  }
  if (stage.travel_m > 0.0 && stroke_m > stage.travel_m) {
    return base::FieldOutOfRange(field, stroke_m,
                                 absl::StrCat("past the stage travel of ", stage.travel_m, " m"));
  }
  return absl::OkStatus();
}

absl::Status ValidateCycleRate(double cycle_hz, const char* field) {
  if (std::isfinite(cycle_hz) && cycle_hz >= kMinCycleHz && cycle_hz <= kMaxCycleHz) {
    return absl::OkStatus();
  }
  return base::InvalidField(field, cycle_hz,
                            absl::StrCat("must be in [", kMinCycleHz, ", ", kMaxCycleHz, "] Hz"));
}

namespace {

struct PaperRoot {
  double cycle_hz = 0.0;  // [Hz]
  QuarterResult quarter;  // the paper quarter at cycle_hz
};

// The paper-mode max rate: the f where the stepped quarter PaperQuarter(1 /
// (4 f)) covers `half_angle` [rad]. Its angle rises monotonically with the
// quarter period, so g(f) = angle - half_angle falls with f. Newton steps
// on g with the scheme's exact slope (PaperQuarterWithSlope), seeded by the
// closed-form rate `seed_hz` (the paper's stepping moves the root by a few
// percent), safeguarded by the bracket the steps find: a step that leaves
// it, or does not halve |g|, bisects. Ends when the step is below a few
// ulps of f: the root of the same stepped scheme as a bracketed solve to
// 1e-13 finds, in about a third of the evaluations.
absl::StatusOr<PaperRoot> SolvePaperRate(const TorqueEnvelope& env, double half_angle, int steps,
                                         double seed_hz) {
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();  // g(lo) > 0 > g(hi)
  double f = seed_hz;
  double previous_abs_g = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 200; ++i) {
    const double quarter_s = 0.25 / f;
    const PaperQuarterSlope q = PaperQuarterWithSlope(env, quarter_s, steps);
    const double g = q.quarter.angle_rad - half_angle;
    if (g == 0.0) return PaperRoot{f, q.quarter};
    (g > 0.0 ? lo : hi) = f;
    // dg/df = d angle / dQ * dQ/df, with Q = 1 / (4 f).
    const double slope = -q.angle_per_quarter_period * quarter_s / f;
    double next = slope < 0.0 && std::isfinite(slope) ? f - g / slope : 0.5 * (lo + hi);
    const bool bracketed = lo > 0.0 && std::isfinite(hi);
    const bool halved = std::fabs(g) <= 0.5 * previous_abs_g;
    if (bracketed && (!(next > lo && next < hi) || !halved)) {
      next = 0.5 * (lo + hi);
    } else if (!bracketed) {
      next = std::clamp(next, 0.5 * f, 2.0 * f);  // no bracket yet: at most a factor 2
    }
    previous_abs_g = std::fabs(g);
    if (std::fabs(next - f) <= 4.0 * std::numeric_limits<double>::epsilon() * f ||
        (bracketed && hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi)) {
      return PaperRoot{f, q.quarter};
    }
    f = next;
  }
  return absl::InternalError(absl::StrCat("the paper-mode max rate did not converge near ", f,
                                          " Hz (bracket [", lo, ", ", hi, "] Hz)"));
}

struct MaxRate {
  double exact_hz = 0.0;  // [Hz] physical mode
  double cycle_hz = 0.0;  // [Hz] in the requested mode
  QuarterResult quarter;  // at cycle_hz
};

absl::StatusOr<MaxRate> SolveMaxRate(const StageModel& stage, const TorqueEnvelope& env,
                                     double stroke_m, const PlannerOptions& options) {
  SHUTTLE_RETURN_IF_ERROR(ValidateStroke(stage, stroke_m, "stroke_m"));
  const AccelerationProfile profile(env.drive_acceleration(), env.speed_cap_rad_s());
  const double half_angle = 0.5 * stroke_m / stage.MetresPerRadian();

  // Closed form: the quarter period is the time to cover half the stroke.
  MaxRate out;
  out.exact_hz = 0.25 / profile.TimeToAngle(half_angle);
  if (!(std::isfinite(out.exact_hz) && out.exact_hz > 0.0)) {
    return base::InvalidField(
        "stroke_m", stroke_m,
        absl::StrCat("no finite max rate on this stage (the drive envelope gives ",
                     env.DriveTorque(0.0), " N m at standstill)"));
  }
  out.cycle_hz = out.exact_hz;
  if (options.mode == PlannerMode::kPaper) {
    SHUTTLE_ASSIGN_OR_RETURN(const PaperRoot root,
                             SolvePaperRate(env, half_angle, options.nodes / 4, out.exact_hz));
    out.cycle_hz = root.cycle_hz;
    out.quarter = root.quarter;
  } else {
    out.quarter = ExactQuarter(env, profile, 0.25 / out.cycle_hz);
  }
  if (!(out.cycle_hz <= kMaxCycleHz)) {
    return base::InvalidField(
        "stroke_m", stroke_m,
        absl::StrCat("so short that its max rate ", out.cycle_hz,
                     " Hz is past the planner's bound of ", kMaxCycleHz, " Hz"));
  }
  return out;
}

}  // namespace

absl::StatusOr<double> MaxRateHz(const StageModel& stage, const TorqueEnvelope& envelope,
                                 double stroke_m, const PlannerOptions& options) {
  SHUTTLE_ASSIGN_OR_RETURN(const MaxRate rate, SolveMaxRate(stage, envelope, stroke_m, options));
  // PlanMaxRate also refuses a stroke whose max-trajectory stroke rounds to
  // no encoder count: the same answer here.
  SHUTTLE_RETURN_IF_ERROR(CountsOf(stage, QuarterStrokeM(stage, rate.quarter)).status());
  return rate.cycle_hz;
}

absl::Status MaxRateRequest::Validate(const StageModel& stage) const {
  SHUTTLE_RETURN_IF_ERROR(base::InField("options", options.Validate()));
  return ValidateStroke(stage, stroke_m, "stroke_m");
}

absl::Status StrokeForRateRequest::Validate() const {
  SHUTTLE_RETURN_IF_ERROR(base::InField("options", options.Validate()));
  return ValidateCycleRate(cycle_hz, "cycle_hz");
}

absl::StatusOr<ServoPlan> PlanMaxRate(const StageModel& stage, const TorqueEnvelope& envelope,
                                      const MaxRateRequest& request) {
  SHUTTLE_ASSIGN_OR_RETURN(
      const MaxRate rate, SolveMaxRate(stage, envelope, request.stroke_m, request.options.planner));
  SHUTTLE_ASSIGN_OR_RETURN(ServoPlan plan,
                           Finish(stage, envelope, request.options, rate.cycle_hz, rate.quarter));
  plan.exact_cycle_hz = rate.exact_hz;
  return plan;
}

absl::StatusOr<ServoPlan> PlanMaxRate(const StageModel& stage, const MaxRateRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, request.options.planner.envelope));
  return PlanMaxRate(stage, env, request);
}

absl::StatusOr<ServoPlan> PlanStrokeForRate(const StageModel& stage, const TorqueEnvelope& env,
                                            const StrokeForRateRequest& request) {
  const double cycle_hz = request.cycle_hz;
  const ServoOptions& options = request.options;
  SHUTTLE_RETURN_IF_ERROR(ValidateCycleRate(cycle_hz, "cycle_hz"));
  const AccelerationProfile profile(env.drive_acceleration(), env.speed_cap_rad_s());
  const QuarterResult q = Quarter(env, profile, options.planner, cycle_hz);
  const double stroke_m = QuarterStrokeM(stage, q);
  if (stage.travel_m > 0.0 && stroke_m > stage.travel_m) {
    return base::FieldOutOfRange(
        "cycle_hz", cycle_hz,
        absl::StrCat("its max stroke of ", stroke_m, " m is past the stage travel of ",
                     stage.travel_m, " m"));
  }
  return Finish(stage, env, options, cycle_hz, q);
}

absl::StatusOr<ServoPlan> PlanStrokeForRate(const StageModel& stage,
                                            const StrokeForRateRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(request.Validate());
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, request.options.planner.envelope));
  return PlanStrokeForRate(stage, env, request);
}

}  // namespace shuttle::planner
