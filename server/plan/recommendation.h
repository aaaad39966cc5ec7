// The one answer a Plan leads with (Recommendation, plan_types.h), and the
// refusal of a rate the motor cannot reach (rate_out_of_reach.h). Core
// types only; the searches are the planner's (planner/programmable.h).
//
// What is recommended, by goal:
//  - max rate, stroke for rate: the plan's settings when the motor follows
//    them, or when its lag (planner MaxFollowingErrorRad) stays within
//    kTrackingLimitShare of the axis's tracking limit; otherwise the
//    highest acceleration limit between the followable (feasible) one and
//    the plan's whose lag does (kind "tracking");
//  - stroke for rate: the longest stroke whose settings keep the rate;
//  - max rate with a duty: the highest rate that holds it (planner/duty.h);
//  - fixed rate: the gentlest settings that keep the rate (rate_settings.h)
//    and lag within kTrackingLimitShare of the tracking limit; where those
//    lag past it, the fastest settings that stay within it (as for a max
//    rate) slowed to the rate by their dwell. Refused only when neither
//    exists, with the highest rate and longest stroke such settings reach;
//    a profile shapes the settings only when the request asks for one;
//  - predict: the settings given.
// Each with its prediction and band, followability, and the thermal check
// of the cycle the axis runs with them (planner/vendor_cycle.h).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/server/plan/plan_types.h"

namespace shuttle::server {

// [-] The share of the tracking limit a recommended lag may use: the rest
// is the margin for what the model leaves out (the servo's own error,
// encoder noise, RAS smoothing).
inline constexpr double kTrackingLimitShare = 0.8;

// What every recommendation of one Plan shares.
struct AnswerContext {
  const planner::StageModel& stage;
  const planner::TorqueEnvelope& envelope;
  const planner::ServoOptions& options;
  const ReportOptions& reports;
};

// `settings` and their prediction, followability and thermal check; `kind`,
// `binding` and `why` as given.
Recommendation MakeRecommendation(const AnswerContext& context,
                                  const planner::VendorSettings& settings,
                                  const planner::VendorPrediction& prediction,
                                  RecommendationKind kind, const planner::BindingConstraint& binding,
                                  const std::string& why);

// The recommendation beside a max-rate or stroke-for-rate plan whose
// settings are `plan.vendor_settings` (see the header comment).
Recommendation RecommendServoPlan(const AnswerContext& context, const planner::ServoPlan& plan);

// The recommendation beside a stroke-for-rate plan `plan` at `cycle_hz`
// [Hz]: the longest stroke whose settings worth programming keep the rate
// (the max trajectory's stroke is longer: it has no per-move overhead),
// those settings slowed to the rate by their dwell; the max trajectory's
// recommendation when none does.
Recommendation RecommendStrokeForRate(const AnswerContext& context, const planner::ServoPlan& plan,
                                      double cycle_hz);

// A fixed-rate goal's answer on `request`'s plan `plan`: refused with
// RateOutOfReachError when the motor cannot keep the rate at the stroke and
// profile (unless allow_shorter_stroke), else the gentlest settings that keep
// it, as the result's settings and its recommendation.
absl::Status AnswerFixedRate(const AnswerContext& context, const FixedRateGoal& goal,
                             const planner::FixedRateRequest& request,
                             const planner::FixedRatePlan& plan, PlanResult& out);

// A max-rate goal with a duty: the highest rate that holds it replaces the
// max-rate plan `plan`'s settings, as the result's and its recommendation.
absl::Status AnswerDuty(const AnswerContext& context, const Duty& duty,
                        const planner::ServoPlan& plan, PlanResult& out);

}  // namespace shuttle::server
