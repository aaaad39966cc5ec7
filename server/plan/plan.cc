// The Plan use case: goal by goal, the planner's plan, the reports and the
// recommendation, into a PlanResult.
#include "shuttle/server/plan/plan.h"

#include <algorithm>
#include <variant>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/units.h"
#include "shuttle/server/plan/assumptions.h"
#include "shuttle/server/plan/plan_reports.h"
#include "shuttle/server/plan/recommendation.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {
namespace {

// The max trajectory of a max-rate or stroke-for-rate plan, sampled at the
// options' nodes (what `plot trajectory` draws), unless omitted.
void SampleMaxTrajectory(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                         const planner::ServoOptions& options, const PlanCall& call,
                         double cycle_hz, PlanResult& out) {
  if (call.omit_trajectory) return;
  planner::SampledTrajectory cycle;
  planner::SampleMaxTrajectory(envelope, stage.MetresPerRadian(), cycle_hz, options.planner, cycle);
  out.trajectory = std::move(cycle);
}

void TakeServoPlan(const planner::ServoPlan& plan, PlanResult& out) {
  out.branch = PlanBranch::kMaxTrajectory;
  out.trajectory_name = absl::StrFormat(
      "the max trajectory at %.4g m and %.4g Hz (the paper's method, without the dwell and the "
      "drive's per-move overhead); vendor_settings are its settings, the recommendation what is "
      "programmed",
      plan.stroke_m, plan.cycle_hz);
  out.branch_reason = plan.reaches_speed_cap
                          ? "the max trajectory reaches the motor's speed limit"
                          : "the max trajectory accelerates on the envelope for a quarter period";
  out.stroke_m = plan.stroke_m;
  out.cycle_hz = plan.cycle_hz;
  out.peak_rpm = plan.peak_speed_rpm;
  out.settings = PredictedSettings{plan.vendor_settings, plan.prediction,
                                   TimingSource(plan.vendor_settings.timing)};
  out.binding = plan.binding;
  out.reaches_speed_cap = plan.reaches_speed_cap;
  out.leans_on_torque_floor = plan.leans_on_torque_floor;
}

// The max trajectory's own warning, where its settings are what is
// programmed (not a duty's, nor a shorter stroke's).
void WarnOfTheMaxTrajectory(const planner::ServoPlan& plan, PlanResult& out) {
  if (plan.leans_on_torque_floor) {
    out.warnings.push_back("the max trajectory leans on the model's torque floor at speed");
  }
}

absl::Status PlanMaxRateGoal(const planner::StageModel& stage, const PreparedPlan& prepared,
                             const PlanCall& call, const MaxRateGoal& goal, PlanResult& out) {
  const planner::ServoOptions& options = prepared.options;
  const bool full = call.detail == PlanDetail::kFull || call.detail == PlanDetail::kReports;
  const bool recommend = call.detail == PlanDetail::kFull || call.detail == PlanDetail::kAnswer;
  // The planner checks the stroke (once, in PlanMaxRate); without an
  // envelope, its order of checks still holds: the stroke first.
  if (!prepared.envelope.ok()) {
    if (absl::Status s = planner::ValidateStroke(stage, goal.stroke_m, "stroke_m"); !s.ok()) {
      return AtGoal(s, "max_rate");
    }
    return AtGoal(prepared.envelope.status(), "max_rate");
  }
  auto plan = planner::PlanMaxRate(stage, *prepared.envelope, {goal.stroke_m, options});
  if (!plan.ok()) return AtGoal(plan.status(), "max_rate");
  TakeServoPlan(*plan, out);
  SampleMaxTrajectory(stage, *prepared.envelope, options, call, plan->cycle_hz, out);
  const AnswerContext answer{stage, *prepared.envelope, options, prepared.reports};
  if (goal.duty.has_value()) {
    SHUTTLE_RETURN_IF_ERROR(AnswerDuty(answer, *goal.duty, *plan, out));
    // The duty's settings replace the max trajectory's.
    out.trajectory_name = absl::StrFormat(
        "the max trajectory at %.4g m and %.4g Hz (the paper's method, without the dwell and "
        "the drive's per-move overhead) gives stroke_m, cycle_hz and peak_rpm; vendor_settings, "
        "their prediction and binding are the duty's, which the recommendation programs",
        plan->stroke_m, plan->cycle_hz);
  } else {
    WarnOfTheMaxTrajectory(*plan, out);
    if (recommend) out.recommendation = RecommendServoPlan(answer, *plan);
  }
  if (full) {
    // The plan's own rates, so the time-optimal report does not solve
    // them again: the symmetric (physical) one always, the paper one
    // when the plan is the report's paper comparison (200 nodes).
    planner::KnownMaxRates known;
    known.symmetric_hz = plan->exact_cycle_hz;
    if (options.planner.mode == planner::PlannerMode::kPaper &&
        options.planner.nodes == planner::TimeOptimalRequest().paper_nodes) {
      known.paper_hz = plan->cycle_hz;
    }
    AddServoReports(stage, *prepared.envelope, known, options, plan->stroke_m,
                    out.settings->settings, out);
  }
  return absl::OkStatus();
}

absl::Status PlanStrokeForRateGoal(const planner::StageModel& stage, const PreparedPlan& prepared,
                                   const PlanCall& call, const StrokeForRateGoal& goal,
                                   PlanResult& out) {
  const planner::ServoOptions& options = prepared.options;
  if (absl::Status s = planner::ValidateCycleRate(goal.cycle_hz, "cycle_hz"); !s.ok()) {
    return AtGoal(s, "stroke_for_rate");
  }
  if (!prepared.envelope.ok()) return AtGoal(prepared.envelope.status(), "stroke_for_rate");
  auto plan = planner::PlanStrokeForRate(stage, *prepared.envelope, {goal.cycle_hz, options});
  if (!plan.ok()) return AtGoal(plan.status(), "stroke_for_rate");
  TakeServoPlan(*plan, out);
  SampleMaxTrajectory(stage, *prepared.envelope, options, call, plan->cycle_hz, out);
  if (call.detail == PlanDetail::kFull || call.detail == PlanDetail::kAnswer) {
    out.recommendation = RecommendStrokeForRate(
        {stage, *prepared.envelope, options, prepared.reports}, *plan, goal.cycle_hz);
  }
  // Settings at a shorter stroke than the max trajectory's are not its.
  if (!out.recommendation.has_value() ||
      out.recommendation->kind != RecommendationKind::kTargetRate) {
    WarnOfTheMaxTrajectory(*plan, out);
  }
  if (call.detail == PlanDetail::kFull || call.detail == PlanDetail::kReports) {
    AddServoReports(stage, *prepared.envelope, {}, options, plan->stroke_m,
                    plan->vendor_settings, out);
  }
  return absl::OkStatus();
}

absl::Status PlanPredictGoal(const planner::StageModel& stage, const PreparedPlan& prepared,
                             const PlanCall& call, const PredictGoal& goal, PlanResult& out) {
  const planner::ServoOptions& options = prepared.options;
  planner::VendorSettings vs = goal.settings;
  vs.timing = vs.timing.Or(options.timing);  // the settings' own, else the options'
  // On the Plan's envelope; without one, the path that builds it says
  // why there is none (after any error in the settings).
  auto p = prepared.envelope.ok()
               ? planner::PredictVendorCycle(stage, *prepared.envelope, vs)
               : planner::PredictVendorCycle(stage, options.planner.envelope, vs);
  if (!p.ok()) {
    return AtGoal(p.status(), "predict",
                  {{"vendor_settings", "predict.vendor_settings"},
                   {"vendor_settings.timing", "predict.vendor_settings"}});
  }
  out.branch = PlanBranch::kVendorPrediction;
  out.branch_reason = p->binding.detail;
  out.trajectory_name = "the settings given, as the motor runs them";
  out.stroke_m = planner::CountsToStroke(stage, vs.distance_counts);
  out.cycle_hz = p->predicted_cycle_hz;
  out.peak_rpm = p->peak_speed_rpm;
  out.reaches_speed_cap = p->peak_speed_rpm >= stage.motor.max_speed_rpm * (1.0 - 1e-9);
  out.settings = PredictedSettings{vs, *p, TimingSource(vs.timing)};
  out.binding = p->binding;
  if (p->envelope_limits_acceleration) {
    out.warnings.push_back(
        "the torque envelope cannot follow the commanded acceleration at speed: the axis lags "
        "the command");
  }
  const bool recommend = call.detail == PlanDetail::kFull || call.detail == PlanDetail::kAnswer;
  if (recommend && prepared.envelope.ok()) {
    out.recommendation = MakeRecommendation({stage, *prepared.envelope, options, prepared.reports},
                                            vs, *p, RecommendationKind::kPredict, p->binding,
                                            "the settings given, as the motor runs them");
  }
  if ((call.detail == PlanDetail::kFull || call.detail == PlanDetail::kReports) &&
      prepared.envelope.ok()) {
    AddPredictReports(stage, *prepared.envelope, options, vs, out);
  }
  return absl::OkStatus();
}

absl::Status PlanFixedRateGoal(const planner::StageModel& stage, const PreparedPlan& prepared,
                               const PlanCall& call, const FixedRateGoal& goal, PlanResult& out) {
  planner::FixedRateRequest r;
  r.profile.shape = goal.shape;
  if (goal.ramp_fraction != 0.0) r.profile.ramp_fraction = goal.ramp_fraction;
  r.stroke_m = goal.stroke_m;
  r.cycle_hz = goal.cycle_hz;
  r.options = prepared.options.planner;
  // FixedRateGoal holds the profile flat.
  static constexpr FieldOrigin kProfileFlat[] = {{"profile", "fixed_rate"}};
  // The planner checks the request (once, in PlanFixedRate); without an
  // envelope, its order of checks still holds: the request first.
  if (!prepared.envelope.ok()) {
    if (absl::Status s = r.Validate(stage); !s.ok()) return AtGoal(s, "fixed_rate", kProfileFlat);
    return AtGoal(prepared.envelope.status(), "fixed_rate");
  }
  auto plan = planner::PlanFixedRate(stage, *prepared.envelope, r);
  if (!plan.ok()) return AtGoal(plan.status(), "fixed_rate", kProfileFlat);
  out.branch = plan->branch == planner::Branch::kRealTorque ? PlanBranch::kRealTorque
                                                            : PlanBranch::kMaxToReal;
  out.branch_reason = plan->branch_reason;
  const std::string shape = planner::ProfileShapeName(goal.shape);
  const char* role = goal.profile_given
                         ? ", which shapes the settings"
                         : ", reported beside the settings, not what is programmed";
  out.trajectory_name =
      plan->branch == planner::Branch::kMaxToReal
          ? absl::StrFormat("the max trajectory at %g Hz and %.4g m: the %s profile's shape "
                            "over %.4g m at that rate peaks past the motor's speed, so the "
                            "paper's method takes the max trajectory instead%s",
                            goal.cycle_hz, plan->achieved_stroke_m, shape, goal.stroke_m, role)
          : absl::StrFormat("the %s profile at %g Hz and %.4g m (the paper's method)%s", shape,
                            goal.cycle_hz, plan->achieved_stroke_m, role);
  out.reaches_speed_cap = plan->binding.limit == planner::Limit::kSpeedCap;
  out.stroke_m = plan->achieved_stroke_m;
  out.cycle_hz = goal.cycle_hz;
  out.peak_rpm = plan->peak_rpm;
  out.binding = plan->binding;
  // The profile's own warnings concern its trajectory: they are the
  // answer's only when the request asked for the profile.
  if (goal.profile_given) {
    for (const std::string& w : plan->warnings) {
      out.warnings.push_back(absl::StrCat("the ", planner::ProfileShapeName(goal.shape),
                                          " profile's trajectory: ", w));
    }
  }
  out.leans_on_torque_floor = plan->leans_on_torque_floor;
  out.fixed_rate = FixedRateFigures{plan->desired_peak_rpm,        plan->max_trajectory_peak_rpm,
                                    plan->max_trajectory_stroke_m, plan->end_position_drift_m,
                                    plan->end_velocity_drift_m_s,  plan->peak_motor_torque_n_m,
                                    plan->rms_motor_torque_n_m,    plan->capped_nodes};
  if (!call.omit_trajectory) {
    out.trajectory = plan->real;
    out.desired = plan->desired;
  }
  const AnswerContext answer{stage, *prepared.envelope, prepared.options, prepared.reports};
  // Paper columns only, a profile that cannot keep the stroke is still
  // refused unless the stroke may shrink (a sweep's points as a Plan).
  const bool gives_up = plan->branch == planner::Branch::kMaxToReal;
  if (call.detail != PlanDetail::kPaperOnly || (gives_up && !goal.allow_shorter_stroke)) {
    SHUTTLE_RETURN_IF_ERROR(AnswerFixedRate(answer, goal, r, *plan, out));
  } else if (gives_up) {
    out.stroke_shortfall_m = std::max(0.0, goal.stroke_m - plan->achieved_stroke_m);
  }
  if (call.detail == PlanDetail::kFull || call.detail == PlanDetail::kReports) {
    AddFixedRateReports(stage, *prepared.envelope, r, !call.omit_trajectory, out);
  }
  return absl::OkStatus();
}

// Ends `text` as a sentence: a full stop unless it has one (or ! or ?).
void EndSentence(std::string& text) {
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (!text.empty() && text.back() != '.' && text.back() != '!' && text.back() != '?') {
    text.push_back('.');
  }
}

// Every reason a Plan gives people is a whole sentence (issue 25, item 3).
void EndSentences(PlanResult& out) {
  EndSentence(out.branch_reason);
  EndSentence(out.binding.detail);
  for (std::string& warning : out.warnings) EndSentence(warning);
  if (out.recommendation.has_value()) {
    EndSentence(out.recommendation->why);
    EndSentence(out.recommendation->binding.detail);
  }
}

}  // namespace

const char* TimingSource(const planner::DriveTimingSettings& t) {
  if (t.per_move_overhead_ms) return "request (per_move_overhead_ms)";
  if (t.ras_delay_ms || t.move_done_verify_ms || t.in_range_window_counts) return "request";
  return "defaults";
}

PreparedPlan PreparePlan(const planner::StageModel& stage, const planner::ServoOptions& options,
                         const ReportOptions& reports) {
  PreparedPlan prepared;
  prepared.options = options;
  prepared.reports = reports;
  prepared.envelope = planner::TorqueEnvelope::Create(stage, options.planner.envelope);
  return prepared;
}

absl::StatusOr<PlanResult> RunPlan(const planner::StageModel& stage, const PreparedPlan& prepared,
                                   const PlanCall& call) {
  PlanResult out;
  out.mode = prepared.options.planner.mode;
  out.effective_inertia_kg_m2 = stage.EffectiveInertia();
  absl::Status planned;
  if (const auto* g = std::get_if<MaxRateGoal>(&call.goal)) {
    planned = PlanMaxRateGoal(stage, prepared, call, *g, out);
  } else if (const auto* g = std::get_if<StrokeForRateGoal>(&call.goal)) {
    planned = PlanStrokeForRateGoal(stage, prepared, call, *g, out);
  } else if (const auto* g = std::get_if<PredictGoal>(&call.goal)) {
    planned = PlanPredictGoal(stage, prepared, call, *g, out);
  } else if (const auto* g = std::get_if<FixedRateGoal>(&call.goal)) {
    planned = PlanFixedRateGoal(stage, prepared, call, *g, out);
  } else {
    return base::InvalidField(
        "goal", "not set; give one of fixed_rate, max_rate, stroke_for_rate, predict");
  }
  SHUTTLE_RETURN_IF_ERROR(planned);
  // Every thermal and energy figure is of the cycle the settings to
  // program run, the recommendation's own check included.
  if ((call.detail == PlanDetail::kFull || call.detail == PlanDetail::kReports) &&
      prepared.envelope.ok()) {
    if (std::optional<SettingsToProgram> program = ToProgram(out)) {
      AddProgrammedCycleChecks(stage, *prepared.envelope, prepared.reports, program->settings,
                               program->prediction, out);
    }
  }
  out.assumptions = PlanAssumptions(stage, prepared.options, prepared.reports);
  EndSentences(out);
  return out;
}

absl::StatusOr<ReportOptions> ReportOptionsFor(const ReportRequest& request,
                                               const planner::MotorModel* motor) {
  ReportOptions r;
  const std::string catalogue =
      motor != nullptr ? absl::StrCat("motor catalogue (", motor->name, ")") : "";
  if (request.thermal_time_constant_s.has_value()) {
    r.thermal.time_constant_s = *request.thermal_time_constant_s;
    r.thermal_source = "request";
  } else if (motor != nullptr && motor->thermal_time_constant_s) {
    r.thermal.time_constant_s = *motor->thermal_time_constant_s;
    r.thermal_source = catalogue;
  } else {
    r.thermal_source = absl::StrCat("placeholder (", r.thermal.time_constant_s,
                                    " s): set the motor's thermal_time_constant_s");
    r.thermal_placeholder = true;
  }
  if (request.motor_constant_n_m_per_sqrt_w.has_value()) {
    r.energy.motor_constant_n_m_per_sqrt_w = *request.motor_constant_n_m_per_sqrt_w;
    r.energy_source = "request";
  } else if (motor != nullptr && motor->motor_constant_n_m_per_sqrt_w) {
    r.energy.motor_constant_n_m_per_sqrt_w = *motor->motor_constant_n_m_per_sqrt_w;
    r.energy_source = catalogue;
  } else {
    r.energy_source = absl::StrCat("placeholder (", r.energy.motor_constant_n_m_per_sqrt_w,
                                   " N m/sqrt(W)): set the motor's motor_constant_n_m_per_sqrt_w");
  }
  if (request.regen_efficiency.has_value()) r.energy.regen_efficiency = *request.regen_efficiency;
  if (request.tracking_limit_counts.has_value()) {
    r.tracking_limit_counts = *request.tracking_limit_counts;
    r.tracking_limit_from_request = true;
    r.tracking_limit_source = "request";
    if (!(r.tracking_limit_counts > 0.0 && r.tracking_limit_counts <= kMaxTrackingLimitCounts)) {
      return base::InvalidField("options.tracking_limit_counts", r.tracking_limit_counts,
                                "must be in (0, 1e9]");
    }
  }
  // PlanOptions holds both models' fields flat, the thermal one prefixed.
  SHUTTLE_RETURN_IF_ERROR(
      FromRequest(r.thermal.Validate(), {{"time_constant_s", "options.thermal_time_constant_s"}}));
  SHUTTLE_RETURN_IF_ERROR(FromRequest(r.energy.Validate(), {{"", "options"}}));
  return r;
}

std::optional<SettingsToProgram> ToProgram(const PlanResult& result) {
  if (result.recommendation.has_value()) {
    return SettingsToProgram{result.recommendation->settings, result.recommendation->prediction};
  }
  if (result.settings.has_value()) {
    return SettingsToProgram{result.settings->settings, result.settings->prediction};
  }
  return std::nullopt;
}

}  // namespace shuttle::server
