// The recommendation a Plan leads with, and the refusal of an unreachable rate.
#include "shuttle/server/plan/recommendation.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/duty.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/programmable.h"
#include "shuttle/planner/rate_settings.h"
#include "shuttle/planner/thermal.h"
#include "shuttle/planner/vendor_cycle.h"
#include "shuttle/server/plan/plan.h"
#include "shuttle/server/plan/rate_out_of_reach.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {
namespace {

// Samples of the cycle a recommendation's heating is checked on.
constexpr int kThermalSamples = 400;

double AngleOf(const planner::StageModel& stage, int64_t counts) {
  return planner::CountsToStroke(stage, counts) / stage.MetresPerRadian();
}

// [counts] The modelled lag of `settings` (0 when followed).
double LagCounts(const AnswerContext& c, const planner::VendorSettings& settings,
                 const planner::VendorPrediction& prediction) {
  return planner::LagCounts(c.stage, c.envelope, settings, prediction);
}

absl::StatusOr<double> MaxRateHz(const AnswerContext& c, double stroke_m) {
  return planner::MaxProgrammableRateHz(c.stage, c.envelope, c.options, stroke_m);
}

absl::StatusOr<double> MaxStrokeM(const AnswerContext& c, double cycle_hz) {
  return planner::MaxProgrammableStrokeM(c.stage, c.envelope, c.options, cycle_hz);
}

// The result's own settings and prediction (what FillPrediction did).
void TakeSettings(const planner::VendorSettings& settings,
                  const planner::VendorPrediction& prediction, PlanResult& out) {
  out.settings = PredictedSettings{settings, prediction, TimingSource(settings.timing)};
}

}  // namespace

Recommendation MakeRecommendation(const AnswerContext& c, const planner::VendorSettings& settings,
                                  const planner::VendorPrediction& prediction,
                                  RecommendationKind kind, const planner::BindingConstraint& binding,
                                  const std::string& why) {
  Recommendation out;
  out.settings = settings;
  out.prediction = prediction;
  out.stroke_m = planner::CountsToStroke(c.stage, settings.distance_counts);
  out.followable = planner::CheckFollowable(c.envelope, settings).followable;
  out.kind = kind;
  out.binding = binding;
  std::string sentence = why;
  const planner::SampledTrajectory cycle = planner::SampleVendorCycle(
      c.envelope, c.stage.MetresPerRadian(), AngleOf(c.stage, settings.distance_counts), settings,
      prediction, kThermalSamples);
  absl::StatusOr<planner::ThermalCheck> thermal =
      planner::CheckThermal(c.stage.motor, cycle, c.reports.thermal);
  out.thermal_time_constant_source = c.reports.thermal_source;
  if (thermal.ok()) {
    out.thermal_continuous = thermal->continuous;
    out.thermal_time_allowed_s =
        std::isfinite(thermal->time_allowed_s) ? thermal->time_allowed_s : 0.0;
    if (!thermal->continuous) {
      absl::StrAppendFormat(&sentence,
                            "; they heat the motor past its rated RMS torque (%.3g of "
                            "%.3g N m): about %.0f s from cold",
                            thermal->rms_torque_n_m, thermal->rated_torque_n_m,
                            out.thermal_time_allowed_s);
      if (c.reports.thermal_placeholder) {
        absl::StrAppend(&sentence, " with a placeholder thermal time constant (",
                        c.reports.thermal.time_constant_s,
                        " s): set the motor's thermal_time_constant_s for a real figure");
      }
    }
  } else {
    absl::StrAppend(&sentence, "; heating not checked: ", thermal.status().message());
  }
  out.why = sentence;
  return out;
}

Recommendation RecommendServoPlan(const AnswerContext& c, const planner::ServoPlan& plan) {
  const planner::VendorSettings& max = plan.vendor_settings;
  const planner::Followability follow = planner::CheckFollowable(c.envelope, max);
  if (follow.followable) {
    return MakeRecommendation(c, max, plan.prediction, RecommendationKind::kMaxRate, plan.binding,
                              "the max-rate plan's settings: the motor follows them at every "
                              "speed");
  }
  const double limit = kTrackingLimitShare * c.reports.tracking_limit_counts;
  const double max_lag = LagCounts(c, max, plan.prediction);
  if (max_lag <= limit) {
    return MakeRecommendation(
        c, max, plan.prediction, RecommendationKind::kMaxRate, plan.binding,
        absl::StrFormat("the max-rate plan's settings: the motor cannot follow the commanded "
                        "acceleration above %.0f rpm and lags by up to %.0f counts, within "
                        "%.0f%% of the tracking limit of %.0f counts; the prediction includes "
                        "the lag",
                        follow.first_failing_speed_rpm, max_lag, 100.0 * kTrackingLimitShare,
                        c.reports.tracking_limit_counts));
  }
  planner::FeasibleSettingsRequest f;
  f.stroke_m = plan.stroke_m;
  f.options = c.options;
  absl::StatusOr<planner::FeasibleSettings> feasible =
      planner::PlanFeasibleSettings(c.stage, c.envelope, f);
  if (!feasible.ok()) {
    return MakeRecommendation(
        c, max, plan.prediction, RecommendationKind::kMaxRate, plan.binding,
        absl::StrCat("the max-rate plan's settings, though they lag by ", max_lag,
                     " counts (no followable settings: ", feasible.status().message(), ")"));
  }
  // Between the followable settings (no lag) and the max-rate ones (past
  // the limit): the fastest whose lag stays within it.
  const planner::VendorSettings chosen =
      planner::TrackingLimitedSettings(c.stage, c.envelope, feasible->settings, max, limit);
  const planner::VendorPrediction prediction =
      planner::PredictOnEnvelope(c.stage, c.envelope, chosen);
  const double lag = LagCounts(c, chosen, prediction);
  const planner::BindingConstraint binding{
      planner::Limit::kTorqueEnvelope, follow.first_failing_speed_rpm,
      "the tracking limit: a higher acceleration limit lags the command past it"};
  return MakeRecommendation(
      c, chosen, prediction, RecommendationKind::kTracking, binding,
      absl::StrFormat("the max-rate plan's settings would lag by up to %.0f counts, past %.0f%% "
                      "of the tracking limit of %.0f counts; these lag by %.0f and predict "
                      "%.4g Hz, against %.4g Hz for the max-rate settings and %.4g Hz for the "
                      "fully followable ones",
                      max_lag, 100.0 * kTrackingLimitShare, c.reports.tracking_limit_counts, lag,
                      prediction.predicted_cycle_hz, plan.prediction.predicted_cycle_hz,
                      feasible->prediction.predicted_cycle_hz));
}

// A fixed rate: refused when the motor cannot keep it at the stroke (unless
// the stroke may shrink), else the gentlest settings that keep it.
absl::Status AnswerFixedRate(const AnswerContext& a, const FixedRateGoal& goal,
                             const planner::FixedRateRequest& request,
                             const planner::FixedRatePlan& plan, PlanResult& out) {
  const double rate_hz = goal.cycle_hz;
  const double requested_m = goal.stroke_m;
  const bool profile_gives_up = plan.branch == planner::Branch::kMaxToReal;
  const auto refuse = [&](const std::string& reason) {
    double max_hz = MaxRateHz(a, requested_m).value_or(0.0);
    double max_stroke_m = MaxStrokeM(a, rate_hz).value_or(0.0);
    if (profile_gives_up && plan.desired_peak_rpm > 0.0) {
      max_hz = std::min(max_hz, planner::ProfileMaxRateHz(a.stage, request));
      max_stroke_m = std::min(max_stroke_m,
                              requested_m * plan.max_trajectory_peak_rpm / plan.desired_peak_rpm);
    }
    return RateOutOfReachError(
        {"fixed_rate.cycle_hz", rate_hz, requested_m, max_hz, max_stroke_m, reason});
  };
  const std::string profile = planner::ProfileShapeName(request.profile.shape);
  if (profile_gives_up && !goal.allow_shorter_stroke) {
    // The servo's own trapezoid may go faster than the profile: say so.
    const double servo_hz = MaxRateHz(a, requested_m).value_or(0.0);
    return refuse(absl::StrFormat(
        "the %s profile peaks at %.0f rpm, past the %.0f rpm the motor reaches at that rate; the "
        "max-rate vendor settings alone reach %.4g Hz at that stroke (plan --stroke)",
        profile, plan.desired_peak_rpm, plan.max_trajectory_peak_rpm, servo_hz));
  }
  planner::RateSettingsRequest r;
  r.stroke_m = profile_gives_up ? std::min(requested_m, plan.achieved_stroke_m) : requested_m;
  r.cycle_hz = rate_hz;
  r.options = a.options;
  // Above what the max-rate plan predicts for the stroke (within the
  // tolerance) no settings worth programming keep the rate.
  const auto settings_for = [&]() -> absl::StatusOr<planner::RateSettings> {
    absl::StatusOr<double> max_hz = MaxRateHz(a, r.stroke_m);
    if (max_hz.ok() && rate_hz > *max_hz * (1.0 + planner::kRateTolerance)) {
      return base::FieldOutOfRange(
          "cycle_hz", absl::StrFormat("%g", rate_hz),
          absl::StrFormat("above the %.4g Hz the max-rate settings predict at %.4g m (the move, "
                          "the drive's per-move overhead and the dwell)",
                          *max_hz, r.stroke_m));
    }
    return planner::PlanSettingsForRate(a.stage, a.envelope, r);
  };
  // The planner's reason: the rule its field error breaks.
  const auto reason_of = [](const absl::Status& status) {
    const std::optional<base::FieldError> field = base::FieldErrorOf(status);
    return field ? field->rule : std::string(status.message());
  };
  absl::StatusOr<planner::RateSettings> settings = settings_for();
  if (!settings.ok() && settings.status().code() == absl::StatusCode::kOutOfRange) {
    const std::string why_not = reason_of(settings.status());
    if (!goal.allow_shorter_stroke) return refuse(why_not);
    absl::StatusOr<double> longest = MaxStrokeM(a, rate_hz);
    if (!longest.ok() || *longest <= 0.0) return refuse(why_not);
    r.stroke_m = *longest;
    settings = settings_for();
  }
  if (settings.ok()) {
    // Settings that would trip the axis's tracking limit are no answer.
    const double lag = LagCounts(a, settings->settings, settings->prediction);
    if (lag > kTrackingLimitShare * a.reports.tracking_limit_counts) {
      return refuse(absl::StrFormat(
          "the settings that keep it lag the command by up to %.0f counts, past %.0f%% of the "
          "tracking limit of %.0f counts",
          lag, 100.0 * kTrackingLimitShare, a.reports.tracking_limit_counts));
    }
  }
  if (!settings.ok()) {
    // The request was built from the goal (stroke, rate) and the options
    // (PlanOptions holds the planner's and the drive timing's fields flat).
    return FromRequest(settings.status(), {{"", "fixed_rate"},
                                           {"options", "options"},
                                           {"options.planner", "options"},
                                           {"options.timing", "options"},
                                           {"stage", "stage"}});
  }
  TakeSettings(settings->settings, settings->prediction, out);
  const double shortfall_m = std::max(0.0, requested_m - r.stroke_m);
  out.stroke_shortfall_m = shortfall_m;
  std::string why = absl::StrFormat("the gentlest settings that keep %g Hz at %.4g m: %s", rate_hz,
                                    r.stroke_m, settings->binding.detail);
  if (shortfall_m > 0.0) {
    why = absl::StrFormat(
              "stroke shortfall: %.4g m, %.1f%% short of the %.4g m requested "
              "(allow_shorter_stroke); ",
              shortfall_m, 100.0 * shortfall_m / requested_m, requested_m) +
          why;
  }
  out.recommendation = MakeRecommendation(a, settings->settings, settings->prediction,
                                          RecommendationKind::kTargetRate, settings->binding, why);
  out.recommendation->stroke_shortfall_m = shortfall_m;
  return absl::OkStatus();
}

// A max rate with a duty: the highest rate that holds it replaces the max
// rate's settings.
absl::Status AnswerDuty(const AnswerContext& a, const Duty& duty, const planner::ServoPlan& plan,
                        PlanResult& out, planner::SampledTrajectory& cycle) {
  planner::DutyRequest d;
  if (duty.continuous == (duty.duration_s != 0.0)) {
    return base::InvalidField("max_rate.duty.duration_s", duty.duration_s,
                              "give continuous or a duration_s > 0, not both or neither");
  }
  if (!duty.continuous) {
    if (!(std::isfinite(duty.duration_s) && duty.duration_s > 0.0)) {
      return base::InvalidField("max_rate.duty.duration_s", duty.duration_s, "must be > 0 s");
    }
    d.duration_s = duty.duration_s;
  }
  d.settings.stroke_m = plan.stroke_m;
  d.settings.cycle_hz = plan.prediction.predicted_cycle_hz;
  d.settings.options = a.options;
  d.thermal = a.reports.thermal;
  absl::StatusOr<planner::DutyPlan> held = planner::PlanForDuty(a.stage, a.envelope, d);
  if (!held.ok()) {
    // The duty as a whole: its search plans the rates it tries itself.
    return base::OnField("max_rate.duty", held.status());
  }
  TakeSettings(held->settings.settings, held->settings.prediction, out);
  out.branch = PlanBranch::kDuty;
  const std::string duty_text = duty.continuous
                                    ? std::string("continuously")
                                    : absl::StrFormat("for %g s from cold", duty.duration_s);
  const std::string why =
      held->at_ceiling
          ? absl::StrFormat("the max rate holds %s: heat does not bind", duty_text)
          : absl::StrFormat(
                "the highest rate the motor holds %s (RMS torque %.3g N m against "
                "the rated %.3g N m, thermal time constant %g s%s), %.1f%% below "
                "the max rate",
                duty_text, held->thermal.rms_torque_n_m, held->thermal.rated_torque_n_m,
                held->thermal.time_constant_s,
                a.reports.thermal_placeholder ? " (a placeholder: set the motor's thermal_time_constant_s)" : "",
                100.0 * (1.0 - held->settings.prediction.predicted_cycle_hz /
                                   plan.prediction.predicted_cycle_hz));
  out.branch_reason = why;
  const planner::BindingConstraint binding =
      held->at_ceiling
          ? held->settings.binding
          : planner::BindingConstraint{planner::Limit::kThermal, held->thermal.rms_speed_rpm, why};
  out.binding = binding;
  out.recommendation = MakeRecommendation(a, held->settings.settings, held->settings.prediction,
                                          RecommendationKind::kDuty, binding, why);
  cycle = std::move(held->cycle);
  return absl::OkStatus();
}

}  // namespace shuttle::server
