// The recommendation a Plan leads with, and the refusal of an unreachable rate.
#include "shuttle/server/plan/recommendation.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/server/wire/conversion.h"
#include "shuttle/server/service/grpc_status.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/duty.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/rate_settings.h"
#include "shuttle/planner/thermal.h"
#include "shuttle/planner/vendor_cycle.h"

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
  const double angle = AngleOf(c.stage, settings.distance_counts);
  const double counts_per_rad = static_cast<double>(settings.distance_counts) / angle;
  return planner::MaxFollowingErrorRad(c.envelope, angle, settings, prediction) * counts_per_rad;
}

planner::VendorPrediction Predict(const AnswerContext& c, const planner::VendorSettings& s) {
  return planner::PredictVendorCycle(c.envelope, AngleOf(c.stage, s.distance_counts), s);
}

// The highest rate at which the fixed-rate profile keeps `request`'s
// stroke (the full planner's real-torque branch) [Hz], by bisection below
// its rate.
double ProfileMaxRateHz(const planner::StageModel& stage, planner::FixedRateRequest request) {
  double lo = std::max(planner::kMinCycleHz, request.cycle_hz * 1e-3), hi = request.cycle_hz;
  const auto keeps = [&](double cycle_hz) {
    request.cycle_hz = cycle_hz;
    absl::StatusOr<planner::FixedRatePlan> plan = planner::PlanFixedRate(stage, request);
    return plan.ok() && plan->branch == planner::Branch::kRealTorque;
  };
  if (!keeps(lo)) return 0.0;
  for (int i = 0; i < 40 && hi / lo - 1.0 > 1e-4; ++i) {
    const double mid = std::sqrt(lo * hi);
    (keeps(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

void FillRecommendation(const AnswerContext& c, const planner::VendorSettings& settings,
                        const planner::VendorPrediction& prediction, v1::RecommendationKind kind,
                        const planner::BindingConstraint& binding, const std::string& why,
                        v1::Recommendation& out) {
  *out.mutable_vendor_settings() = ToWire(settings);
  out.set_predicted_cycle_hz(prediction.predicted_cycle_hz);
  out.set_predicted_cycle_hz_low(prediction.predicted_cycle_hz_low);
  out.set_predicted_cycle_hz_high(prediction.predicted_cycle_hz_high);
  out.set_stroke_m(planner::CountsToStroke(c.stage, settings.distance_counts));
  out.set_followable(planner::CheckFollowable(c.envelope, settings).followable);
  out.set_kind(kind);
  FillBinding(binding, out.mutable_binding());
  std::string sentence = why;
  const planner::SampledTrajectory cycle = planner::SampleVendorCycle(
      c.envelope, c.stage.MetresPerRadian(), AngleOf(c.stage, settings.distance_counts), settings,
      prediction, kThermalSamples);
  absl::StatusOr<planner::ThermalCheck> thermal =
      planner::CheckThermal(c.stage.motor, cycle, c.reports.thermal);
  out.set_thermal_time_constant_source(c.reports.thermal_source);
  if (thermal.ok()) {
    out.set_thermal_continuous(thermal->continuous);
    out.set_thermal_time_allowed_s(std::isfinite(thermal->time_allowed_s) ? thermal->time_allowed_s
                                                                          : 0.0);
    if (!thermal->continuous) {
      absl::StrAppendFormat(&sentence,
                            "; they heat the motor past its rated RMS torque (%.3g of "
                            "%.3g N m): about %.0f s from cold",
                            thermal->rms_torque_n_m, thermal->rated_torque_n_m,
                            out.thermal_time_allowed_s());
      if (c.reports.thermal_placeholder) {
        absl::StrAppend(&sentence, " with a placeholder thermal time constant (",
                        c.reports.thermal.time_constant_s, " s): set the motor's");
      }
    }
  } else {
    absl::StrAppend(&sentence, "; heating not checked: ", thermal.status().message());
  }
  out.set_why(sentence);
}

void RecommendServoPlan(const AnswerContext& c, const planner::ServoPlan& plan,
                        v1::Recommendation& out) {
  const planner::VendorSettings& max = plan.vendor_settings;
  const planner::Followability follow = planner::CheckFollowable(c.envelope, max);
  if (follow.followable) {
    FillRecommendation(c, max, plan.prediction, v1::RECOMMENDATION_KIND_MAX_RATE, plan.binding,
                       "the max-rate plan's settings: the motor follows them at every speed", out);
    return;
  }
  const double limit = kTrackingLimitShare * c.reports.tracking_limit_counts;
  const double max_lag = LagCounts(c, max, plan.prediction);
  if (max_lag <= limit) {
    FillRecommendation(
        c, max, plan.prediction, v1::RECOMMENDATION_KIND_MAX_RATE, plan.binding,
        absl::StrFormat("the max-rate plan's settings: the motor cannot follow the commanded "
                        "acceleration above %.0f rpm and lags by up to %.0f counts, within "
                        "%.0f%% of the tracking limit of %.0f counts; the prediction includes "
                        "the lag",
                        follow.first_failing_speed_rpm, max_lag, 100.0 * kTrackingLimitShare,
                        c.reports.tracking_limit_counts),
        out);
    return;
  }
  planner::FeasibleSettingsRequest f;
  f.stroke_m = plan.stroke_m;
  f.dwell_ms = c.options.dwell_ms;
  f.move_done_delay_ms = c.options.move_done_delay_ms;
  f.timing = c.options.timing;
  f.envelope = c.options.planner.envelope;
  absl::StatusOr<planner::FeasibleSettings> feasible =
      planner::PlanFeasibleSettings(c.stage, c.envelope, f);
  if (!feasible.ok()) {
    FillRecommendation(
        c, max, plan.prediction, v1::RECOMMENDATION_KIND_MAX_RATE, plan.binding,
        absl::StrCat("the max-rate plan's settings, though they lag by ", max_lag,
                     " counts (no followable settings: ", feasible.status().message(), ")"),
        out);
    return;
  }
  // Between the followable settings (lambda 0, no lag) and the max-rate ones
  // (lambda 1, past the limit): the highest lambda whose lag stays within it.
  const planner::VendorSettings& low = feasible->settings;
  const auto between = [&](double lambda) {
    planner::VendorSettings s = max;
    s.vel_limit_rpm = low.vel_limit_rpm + lambda * (max.vel_limit_rpm - low.vel_limit_rpm);
    s.acc_limit_rpm_s = low.acc_limit_rpm_s + lambda * (max.acc_limit_rpm_s - low.acc_limit_rpm_s);
    return planner::RoundForDrive(s, c.stage.motor);
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 20; ++i) {  // lambda to 1e-6
    const double mid = 0.5 * (lo + hi);
    const planner::VendorSettings s = between(mid);
    (LagCounts(c, s, Predict(c, s)) <= limit ? lo : hi) = mid;
  }
  const planner::VendorSettings chosen = between(lo);
  const planner::VendorPrediction prediction = Predict(c, chosen);
  const double lag = LagCounts(c, chosen, prediction);
  const planner::BindingConstraint binding{
      planner::Limit::kTorqueEnvelope, follow.first_failing_speed_rpm,
      "the tracking limit: a higher acceleration limit lags the command past it"};
  FillRecommendation(
      c, chosen, prediction, v1::RECOMMENDATION_KIND_TRACKING, binding,
      absl::StrFormat("the max-rate plan's settings would lag by up to %.0f counts, past %.0f%% "
                      "of the tracking limit of %.0f counts; these lag by %.0f and predict "
                      "%.4g Hz, against %.4g Hz for the max-rate settings and %.4g Hz for the "
                      "fully followable ones",
                      max_lag, 100.0 * kTrackingLimitShare, c.reports.tracking_limit_counts, lag,
                      prediction.predicted_cycle_hz, plan.prediction.predicted_cycle_hz,
                      feasible->prediction.predicted_cycle_hz),
      out);
}

absl::StatusOr<double> MaxProgrammableRateHz(const AnswerContext& c, double stroke_m) {
  absl::StatusOr<planner::ServoPlan> plan =
      planner::PlanMaxRate(c.stage, c.envelope, {stroke_m, c.options});
  if (!plan.ok()) return plan.status();
  return plan->prediction.predicted_cycle_hz;
}

absl::StatusOr<double> MaxProgrammableStrokeM(const AnswerContext& c, double cycle_hz) {
  // The max trajectory's stroke at the rate bounds it: its prediction adds
  // the drive's overhead and the dwell.
  absl::StatusOr<planner::ServoPlan> longest =
      planner::PlanStrokeForRate(c.stage, c.envelope, {cycle_hz, c.options});
  double hi = 0.0;
  if (longest.ok()) {
    hi = longest->stroke_m;
  } else if (longest.status().code() == absl::StatusCode::kOutOfRange && c.stage.travel_m > 0.0) {
    hi = c.stage.travel_m;  // the max trajectory at the rate runs past the travel
  } else {
    return 0.0;
  }
  const auto reaches = [&](double stroke_m) {
    absl::StatusOr<double> hz = MaxProgrammableRateHz(c, stroke_m);
    // A stroke so short that its max rate is past the planner's bound
    // reaches any rate the planner takes.
    if (!hz.ok()) return hz.status().code() == absl::StatusCode::kInvalidArgument;
    return *hz >= cycle_hz;
  };
  if (reaches(hi)) return hi;
  // Two encoder counts: the shortest stroke worth a plan.
  double lo = std::max(planner::kMinStrokeM, 2.0 * planner::CountsToStroke(c.stage, 1));
  if (lo >= hi || !reaches(lo)) return 0.0;
  for (int i = 0; i < 60 && hi - lo > 1e-6 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (reaches(mid) ? lo : hi) = mid;
  }
  return lo;
}

std::string RateOutOfReachTypeUrl() {
  return absl::StrCat("type.googleapis.com/", v1::RateOutOfReach::descriptor()->full_name());
}

absl::Status RateOutOfReachError(const std::string& field, double requested_hz, double stroke_m,
                                 double max_cycle_hz_at_stroke, double max_stroke_m_at_rate,
                                 const std::string& reason) {
  v1::RateOutOfReach detail;
  detail.set_field(field);
  detail.set_requested_cycle_hz(requested_hz);
  detail.set_stroke_m(stroke_m);
  detail.set_max_cycle_hz_at_stroke(max_cycle_hz_at_stroke);
  detail.set_max_stroke_m_at_rate(max_stroke_m_at_rate);
  detail.set_reason(reason);
  absl::Status status = base::FieldOutOfRange(
      field, absl::StrFormat("%g", requested_hz),
      absl::StrFormat("the motor cannot keep %g Hz at a stroke of %g m (%s); at most %.4g Hz at "
                      "that stroke, or at most %.4g m at that rate",
                      requested_hz, stroke_m, reason, max_cycle_hz_at_stroke,
                      max_stroke_m_at_rate));
  status.SetPayload(RateOutOfReachTypeUrl(), absl::Cord(detail.SerializeAsString()));
  return status;
}

// A fixed rate: refused when the motor cannot keep it at the stroke (unless
// the stroke may shrink), else the gentlest settings that keep it.
absl::Status AnswerFixedRate(const AnswerContext& a, const v1::FixedRateGoal& goal,
                             const planner::FixedRateRequest& request,
                             const planner::FixedRatePlan& plan, v1::PlanResponse& out) {
  const double rate_hz = goal.cycle_hz();
  const double requested_m = goal.stroke_m();
  const bool profile_gives_up = plan.branch == planner::Branch::kMaxToReal;
  const auto refuse = [&](const std::string& reason) {
    double max_hz = MaxProgrammableRateHz(a, requested_m).value_or(0.0);
    double max_stroke_m = MaxProgrammableStrokeM(a, rate_hz).value_or(0.0);
    if (profile_gives_up && plan.desired_peak_rpm > 0.0) {
      max_hz = std::min(max_hz, ProfileMaxRateHz(a.stage, request));
      max_stroke_m = std::min(max_stroke_m,
                              requested_m * plan.max_trajectory_peak_rpm / plan.desired_peak_rpm);
    }
    return RateOutOfReachError("fixed_rate.cycle_hz", rate_hz, requested_m, max_hz, max_stroke_m,
                               reason);
  };
  const std::string profile = planner::ProfileShapeName(request.profile.shape);
  if (profile_gives_up && !goal.allow_shorter_stroke()) {
    // The servo's own trapezoid may go faster than the profile: say so.
    const double servo_hz = MaxProgrammableRateHz(a, requested_m).value_or(0.0);
    return refuse(absl::StrFormat(
        "the %s profile peaks at %.0f rpm, past the %.0f rpm the motor reaches at that rate; the "
        "max-rate vendor settings alone reach %.4g Hz at that stroke (plan --stroke)",
        profile, plan.desired_peak_rpm, plan.max_trajectory_peak_rpm, servo_hz));
  }
  planner::RateSettingsRequest r;
  r.stroke_m = profile_gives_up ? std::min(requested_m, plan.achieved_stroke_m) : requested_m;
  r.cycle_hz = rate_hz;
  r.dwell_ms = a.options.dwell_ms;
  r.move_done_delay_ms = a.options.move_done_delay_ms;
  r.timing = a.options.timing;
  // Above what the max-rate plan predicts for the stroke (within the
  // tolerance) no settings worth programming keep the rate.
  const auto settings_for = [&]() -> absl::StatusOr<planner::RateSettings> {
    absl::StatusOr<double> max_hz = MaxProgrammableRateHz(a, r.stroke_m);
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
    if (!goal.allow_shorter_stroke()) return refuse(why_not);
    absl::StatusOr<double> longest = MaxProgrammableStrokeM(a, rate_hz);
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
    // (dwell, delay, timing).
    return FromRequest(settings.status(), {{"", "fixed_rate"},
                                           {"dwell_ms", "options.dwell_ms"},
                                           {"move_done_delay_ms", "options.move_done_delay_ms"},
                                           {"timing", "options"},
                                           {"stage", "stage"}});
  }
  FillPrediction(settings->settings, settings->prediction, out);
  const double shortfall_m = std::max(0.0, requested_m - r.stroke_m);
  out.set_stroke_shortfall_m(shortfall_m);
  std::string why = absl::StrFormat("the gentlest settings that keep %g Hz at %.4g m: %s", rate_hz,
                                    r.stroke_m, settings->binding.detail);
  if (shortfall_m > 0.0) {
    why = absl::StrFormat(
              "stroke shortfall: %.4g m, %.1f%% short of the %.4g m requested "
              "(allow_shorter_stroke); ",
              shortfall_m, 100.0 * shortfall_m / requested_m, requested_m) +
          why;
  }
  v1::Recommendation& rec = *out.mutable_recommendation();
  FillRecommendation(a, settings->settings, settings->prediction,
                     v1::RECOMMENDATION_KIND_TARGET_RATE, settings->binding, why, rec);
  rec.set_stroke_shortfall_m(shortfall_m);
  return absl::OkStatus();
}

// A max rate with a duty: the highest rate that holds it replaces the max
// rate's settings.
absl::Status AnswerDuty(const AnswerContext& a, const v1::Duty& duty,
                        const planner::ServoPlan& plan, v1::PlanResponse& out,
                        planner::SampledTrajectory& cycle) {
  planner::DutyRequest d;
  if (duty.continuous() == (duty.duration_s() != 0.0)) {
    return base::InvalidField("max_rate.duty.duration_s", duty.duration_s(),
                              "give continuous or a duration_s > 0, not both or neither");
  }
  if (!duty.continuous()) {
    if (!(std::isfinite(duty.duration_s()) && duty.duration_s() > 0.0)) {
      return base::InvalidField("max_rate.duty.duration_s", duty.duration_s(), "must be > 0 s");
    }
    d.duration_s = duty.duration_s();
  }
  d.settings.stroke_m = plan.stroke_m;
  d.settings.cycle_hz = plan.prediction.predicted_cycle_hz;
  d.settings.dwell_ms = a.options.dwell_ms;
  d.settings.move_done_delay_ms = a.options.move_done_delay_ms;
  d.settings.timing = a.options.timing;
  d.thermal = a.reports.thermal;
  absl::StatusOr<planner::DutyPlan> held = planner::PlanForDuty(a.stage, a.envelope, d);
  if (!held.ok()) {
    // The duty as a whole: its search plans the rates it tries itself.
    return base::OnField("max_rate.duty", held.status());
  }
  FillPrediction(held->settings.settings, held->settings.prediction, out);
  out.set_branch(v1::BRANCH_DUTY);
  const std::string duty_text = duty.continuous()
                                    ? std::string("continuously")
                                    : absl::StrFormat("for %g s from cold", duty.duration_s());
  const std::string why =
      held->at_ceiling
          ? absl::StrFormat("the max rate holds %s: heat does not bind", duty_text)
          : absl::StrFormat(
                "the highest rate the motor holds %s (RMS torque %.3g N m against "
                "the rated %.3g N m, thermal time constant %g s%s), %.1f%% below "
                "the max rate",
                duty_text, held->thermal.rms_torque_n_m, held->thermal.rated_torque_n_m,
                held->thermal.time_constant_s,
                a.reports.thermal_placeholder ? " (a placeholder: set the motor's)" : "",
                100.0 * (1.0 - held->settings.prediction.predicted_cycle_hz /
                                   plan.prediction.predicted_cycle_hz));
  out.set_branch_reason(why);
  const planner::BindingConstraint binding =
      held->at_ceiling
          ? held->settings.binding
          : planner::BindingConstraint{planner::Limit::kThermal, held->thermal.rms_speed_rpm, why};
  FillBinding(binding, out.mutable_binding());
  FillRecommendation(a, held->settings.settings, held->settings.prediction,
                     v1::RECOMMENDATION_KIND_DUTY, binding, why, *out.mutable_recommendation());
  cycle = std::move(held->cycle);
  return absl::OkStatus();
}

}  // namespace shuttle::server
