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
#include "shuttle/server/plan/plan_reports.h"
#include "shuttle/server/plan/rate_out_of_reach.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {
namespace {

// [counts] The modelled lag of `settings` (0 when followed).
double LagCounts(const AnswerContext& c, const planner::VendorSettings& settings,
                 const planner::VendorPrediction& prediction) {
  return planner::LagCounts(c.stage, c.envelope, settings, prediction);
}

absl::StatusOr<double> MaxStrokeM(const AnswerContext& c, double cycle_hz) {
  return planner::MaxProgrammableStrokeM(c.stage, c.envelope, c.options, cycle_hz);
}

// The result's own settings and prediction (what FillPrediction did).
void TakeSettings(const planner::VendorSettings& settings,
                  const planner::VendorPrediction& prediction, PlanResult& out) {
  out.settings = PredictedSettings{settings, prediction, TimingSource(settings.timing)};
}

// The fastest settings worth programming beside a max-rate plan (see the
// header comment): what RecommendServoPlan recommends, before its thermal check.
struct ReachableSettings {
  planner::VendorSettings settings;
  planner::VendorPrediction prediction;
  RecommendationKind kind = RecommendationKind::kMaxRate;
  planner::BindingConstraint binding;
  std::string why;
};

ReachableSettings ReachableMaxSettings(const AnswerContext& c, const planner::ServoPlan& plan) {
  const planner::VendorSettings& max = plan.vendor_settings;
  const planner::Followability follow = planner::CheckFollowable(c.envelope, max);
  if (follow.followable) {
    return {max, plan.prediction, RecommendationKind::kMaxRate, plan.binding,
            "the max-rate plan's settings: the motor follows them at every speed"};
  }
  const double limit = kTrackingLimitShare * c.reports.tracking_limit_counts;
  const double max_lag = LagCounts(c, max, plan.prediction);
  if (max_lag <= limit) {
    return {max, plan.prediction, RecommendationKind::kMaxRate, plan.binding,
            absl::StrFormat("the max-rate plan's settings: the motor cannot follow the commanded "
                            "acceleration above %.0f rpm and lags by up to %.0f counts, within "
                            "%.0f%% of the tracking limit of %.0f counts; the prediction includes "
                            "the lag",
                            follow.first_failing_speed_rpm, max_lag, 100.0 * kTrackingLimitShare,
                            c.reports.tracking_limit_counts)};
  }
  planner::FeasibleSettingsRequest f;
  f.stroke_m = plan.stroke_m;
  f.options = c.options;
  absl::StatusOr<planner::FeasibleSettings> feasible =
      planner::PlanFeasibleSettings(c.stage, c.envelope, f);
  if (!feasible.ok()) {
    return {max, plan.prediction, RecommendationKind::kMaxRate, plan.binding,
            absl::StrCat("the max-rate plan's settings, though they lag by ", max_lag,
                         " counts (no followable settings: ", feasible.status().message(), ")")};
  }
  // Between the followable settings (no lag) and the max-rate ones (past
  // the limit): the fastest whose lag stays within it.
  const planner::VendorSettings chosen =
      planner::TrackingLimitedSettings(c.stage, c.envelope, feasible->settings, max, limit);
  const planner::VendorPrediction prediction =
      planner::PredictOnEnvelope(c.stage, c.envelope, chosen);
  const double lag = LagCounts(c, chosen, prediction);
  return {chosen, prediction, RecommendationKind::kTracking,
          planner::BindingConstraint{
              planner::Limit::kTorqueEnvelope, follow.first_failing_speed_rpm,
              "the tracking limit: a higher acceleration limit lags the command past it"},
          absl::StrFormat("the max-rate plan's settings would lag by up to %.0f counts, past "
                          "%.0f%% of the tracking limit of %.0f counts; these lag by %.0f and "
                          "predict %.4g Hz, against %.4g Hz for the max-rate settings and %.4g Hz "
                          "for the fully followable ones",
                          max_lag, 100.0 * kTrackingLimitShare, c.reports.tracking_limit_counts,
                          lag, prediction.predicted_cycle_hz, plan.prediction.predicted_cycle_hz,
                          feasible->prediction.predicted_cycle_hz)};
}

// The reachable max settings at `stroke_m` [m]: the max-rate plan's errors
// (a stroke past the travel, ...).
absl::StatusOr<ReachableSettings> ReachableMaxAt(const AnswerContext& c, double stroke_m) {
  absl::StatusOr<planner::ServoPlan> plan =
      planner::PlanMaxRate(c.stage, c.envelope, {stroke_m, c.options});
  if (!plan.ok()) return plan.status();
  return ReachableMaxSettings(c, *plan);
}

// [Hz] The highest rate at `stroke_m` [m] that settings worth programming
// reach: followed, or lagging within the tracking limit.
absl::StatusOr<double> ReachableMaxRateHz(const AnswerContext& c, double stroke_m) {
  absl::StatusOr<ReachableSettings> reachable = ReachableMaxAt(c, stroke_m);
  if (!reachable.ok()) return reachable.status();
  return reachable->prediction.predicted_cycle_hz;
}

// [m] The longest stroke whose reachable max rate is at least `cycle_hz`
// [Hz], to 1e-5 relative; 0 when none is.
double ReachableMaxStrokeM(const AnswerContext& c, double cycle_hz) {
  // The reachable max is never above the max-rate plan's: its stroke bounds.
  const double hi = MaxStrokeM(c, cycle_hz).value_or(0.0);
  if (hi <= 0.0) return 0.0;
  const auto reaches = [&](double stroke_m) {
    absl::StatusOr<double> hz = ReachableMaxRateHz(c, stroke_m);
    if (!hz.ok()) return hz.status().code() == absl::StatusCode::kInvalidArgument;
    return *hz >= cycle_hz;
  };
  return planner::LongestStrokeReaching(c.stage, hi, reaches, 1e-5, 40);
}

// `fast`, slowed to `cycle_hz` [Hz]: its dwell lengthened by the whole ms it
// is early, then its acceleration limit lowered for the fraction of a ms
// left (which only shortens its lag). Nothing when `fast` is slower than the
// rate, or the dwell would pass kMaxDelayMs.
std::optional<planner::RateSettings> SlowedToRate(const AnswerContext& c,
                                                  const ReachableSettings& fast, double cycle_hz) {
  const double fast_hz = fast.prediction.predicted_cycle_hz;
  if (fast_hz < cycle_hz * (1.0 - planner::kRateTolerance)) return std::nullopt;
  planner::VendorSettings s = fast.settings;
  const double early_ms = std::max(0.0, std::floor(1e3 * (0.5 / cycle_hz - 0.5 / fast_hz)));
  s.dwell_ms += early_ms;
  if (s.dwell_ms > planner::kMaxDelayMs) return std::nullopt;
  planner::VendorPrediction p = planner::PredictOnEnvelope(c.stage, c.envelope, s);
  const double acc_rpm_s = s.acc_limit_rpm_s;
  const auto with_acc = [&](double acc) {
    planner::VendorSettings t = s;
    t.acc_limit_rpm_s = acc;
    return planner::RoundForDrive(t, c.stage.motor);
  };
  if (p.predicted_cycle_hz > cycle_hz * (1.0 + 0.5 * planner::kRateTolerance)) {
    // The rate falls as the acceleration limit does: bisect on its log.
    double lo = std::log(std::max(planner::kAccLimitResolutionRpmS, 1e-3 * acc_rpm_s));
    double hi = std::log(acc_rpm_s);
    for (int i = 0; i < 50 && hi - lo > 1e-9; ++i) {
      const double mid = 0.5 * (lo + hi);
      const planner::VendorSettings t = with_acc(std::exp(mid));
      const double hz = planner::PredictOnEnvelope(c.stage, c.envelope, t).predicted_cycle_hz;
      (hz > cycle_hz ? hi : lo) = mid;
    }
    s = with_acc(std::exp(hi));
    p = planner::PredictOnEnvelope(c.stage, c.envelope, s);
  }
  if (std::abs(p.predicted_cycle_hz / cycle_hz - 1.0) > planner::kRateTolerance) {
    return std::nullopt;
  }
  planner::RateSettings out;
  out.settings = s;
  out.prediction = p;
  out.rate_error = p.predicted_cycle_hz / cycle_hz - 1.0;
  out.followable = planner::CheckFollowable(c.envelope, s).followable;
  out.binding = fast.binding;
  out.binding.detail = absl::StrFormat(
      "no gentler settings keep the rate within the tracking limit: the fastest that do (%s, "
      "%.4g Hz) with %g ms more dwell%s",
      fast.kind == RecommendationKind::kTracking ? "lagging within the tracking limit"
                                                 : "the max-rate plan's",
      fast_hz, early_ms,
      s.acc_limit_rpm_s < acc_rpm_s ? " and a lower acceleration limit" : "");
  return out;
}

// The gentlest settings that keep `rate_hz` [Hz] at `stroke_m` [m] within
// the tracking limit; where the gentlest lag past it, the fastest settings
// within it (the reachable max) slowed to the rate by their dwell. The one
// search of every answer that keeps a rate (fixed rate, stroke for rate).
absl::StatusOr<planner::RateSettings> SettingsForRate(const AnswerContext& a, double stroke_m,
                                                      double rate_hz) {
  planner::RateSettingsRequest r;
  r.stroke_m = stroke_m;
  r.cycle_hz = rate_hz;
  r.options = a.options;
  const double lag_limit = kTrackingLimitShare * a.reports.tracking_limit_counts;
  const auto lag_of = [&](const planner::RateSettings& s) {
    return LagCounts(a, s.settings, s.prediction);
  };
  absl::StatusOr<ReachableSettings> fastest = ReachableMaxAt(a, r.stroke_m);
  if (fastest.ok() &&
      rate_hz > fastest->prediction.predicted_cycle_hz * (1.0 + planner::kRateTolerance)) {
    return base::FieldOutOfRange(
        "cycle_hz", absl::StrFormat("%g", rate_hz),
        absl::StrFormat("no settings worth programming reach it: the fastest, which lag "
                        "within %.0f%% of the tracking limit of %.0f counts, predict %.4g Hz at "
                        "%.4g m with the drive's per-move overhead and the dwell",
                        100.0 * kTrackingLimitShare, a.reports.tracking_limit_counts,
                        fastest->prediction.predicted_cycle_hz, r.stroke_m));
  }
  absl::StatusOr<planner::RateSettings> gentlest =
      planner::PlanSettingsForRate(a.stage, a.envelope, r);
  if (gentlest.ok() && lag_of(*gentlest) <= lag_limit) return gentlest;
  if (fastest.ok()) {
    if (std::optional<planner::RateSettings> slowed = SlowedToRate(a, *fastest, rate_hz)) {
      if (lag_of(*slowed) <= lag_limit) return *slowed;
    }
  }
  if (!gentlest.ok()) return gentlest;
  return base::FieldOutOfRange(
      "cycle_hz", absl::StrFormat("%g", rate_hz),
      absl::StrFormat("the settings that keep it lag the command by up to %.0f counts, past "
                      "%.0f%% of the tracking limit of %.0f counts",
                      lag_of(*gentlest), 100.0 * kTrackingLimitShare,
                      a.reports.tracking_limit_counts));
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
  const planner::SampledTrajectory cycle =
      ProgrammedCycle(c.stage, c.envelope, settings, prediction);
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
  const ReachableSettings r = ReachableMaxSettings(c, plan);
  return MakeRecommendation(c, r.settings, r.prediction, r.kind, r.binding, r.why);
}

Recommendation RecommendStrokeForRate(const AnswerContext& c, const planner::ServoPlan& plan,
                                      double cycle_hz) {
  const double longest_m = ReachableMaxStrokeM(c, cycle_hz);
  if (longest_m > 0.0) {
    // As a fixed rate at that stroke would answer it.
    absl::StatusOr<planner::RateSettings> kept = SettingsForRate(c, longest_m, cycle_hz);
    if (kept.ok()) {
      return MakeRecommendation(
          c, kept->settings, kept->prediction, RecommendationKind::kTargetRate, kept->binding,
          absl::StrFormat("the longest stroke whose settings keep %g Hz: %.4g m, against the "
                          "max trajectory's %.4g m, which leaves no time for the dwell and the "
                          "drive's per-move overhead; %s",
                          cycle_hz, planner::CountsToStroke(c.stage, kept->settings.distance_counts),
                          plan.stroke_m, kept->binding.detail));
    }
  }
  return RecommendServoPlan(c, plan);
}

// A fixed rate: refused when no settings worth programming keep it at the
// stroke (or, when the request asks for a profile, the profile cannot keep
// it, unless the stroke may shrink), else the gentlest settings that keep it.
absl::Status AnswerFixedRate(const AnswerContext& a, const FixedRateGoal& goal,
                             const planner::FixedRateRequest& request,
                             const planner::FixedRatePlan& plan, PlanResult& out) {
  const double rate_hz = goal.cycle_hz;
  const double requested_m = goal.stroke_m;
  // Settings to program are the servo's own move; a profile shapes them
  // only when the request asks for one (issue 25).
  const bool profile_gives_up = goal.profile_given && plan.branch == planner::Branch::kMaxToReal;
  // One max rate and one max stroke, both of what would be programmed.
  const auto refuse = [&](const std::string& reason) {
    double max_hz = ReachableMaxRateHz(a, requested_m).value_or(0.0);
    double max_stroke_m = ReachableMaxStrokeM(a, rate_hz);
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
    return refuse(absl::StrFormat(
        "the %s profile asked for peaks at %.0f rpm, past the %.0f rpm the motor reaches at that "
        "rate; without a profile the servo's own move is planned",
        profile, plan.desired_peak_rpm, plan.max_trajectory_peak_rpm));
  }
  // [m] The stroke the settings are planned for.
  double stroke_m = profile_gives_up ? std::min(requested_m, plan.achieved_stroke_m) : requested_m;
  const auto settings_for = [&]() { return SettingsForRate(a, stroke_m, rate_hz); };
  // The planner's reason: the rule its field error breaks.
  const auto reason_of = [](const absl::Status& status) {
    const std::optional<base::FieldError> field = base::FieldErrorOf(status);
    return field ? field->rule : std::string(status.message());
  };
  absl::StatusOr<planner::RateSettings> settings = settings_for();
  // Slower than the drive can command (whole rpm and rpm/s, the longest
  // dwell) is no rate out of reach: the planner's error stands.
  const bool too_slow = !settings.ok() && [&] {
    absl::StatusOr<double> max_hz = ReachableMaxRateHz(a, stroke_m);
    return max_hz.ok() && rate_hz < *max_hz * (1.0 - planner::kRateTolerance);
  }();
  if (!settings.ok() && settings.status().code() == absl::StatusCode::kOutOfRange && !too_slow) {
    const std::string why_not = reason_of(settings.status());
    if (!goal.allow_shorter_stroke) return refuse(why_not);
    const double longest = ReachableMaxStrokeM(a, rate_hz);
    if (longest <= 0.0) return refuse(why_not);
    stroke_m = std::min(stroke_m, longest);
    settings = settings_for();
    if (!settings.ok() && settings.status().code() == absl::StatusCode::kOutOfRange) {
      return refuse(reason_of(settings.status()));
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
  const double settings_stroke_m =
      planner::CountsToStroke(a.stage, settings->settings.distance_counts);
  const double shortfall_m = std::max(0.0, requested_m - std::max(stroke_m, settings_stroke_m));
  out.stroke_shortfall_m = shortfall_m;
  std::string why = absl::StrFormat("the gentlest settings that keep %g Hz at %.4g m: %s", rate_hz,
                                    stroke_m, settings->binding.detail);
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
                        PlanResult& out) {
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
  return absl::OkStatus();
}

}  // namespace shuttle::server
