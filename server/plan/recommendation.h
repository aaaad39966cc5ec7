// The one answer a Plan leads with (v1::Recommendation), and the refusal of
// a rate the motor cannot reach (v1::RateOutOfReach). Part of the
// conversion layer: it calls the planner and fills shuttle.v1 messages.
//
// What is recommended, by goal:
//  - max rate, stroke for rate: the plan's settings when the motor follows
//    them, or when its lag (planner MaxFollowingErrorRad) stays within
//    kTrackingLimitShare of the axis's tracking limit; otherwise the
//    highest acceleration limit between the followable (feasible) one and
//    the plan's whose lag does (kind "tracking");
//  - max rate with a duty: the highest rate that holds it (planner/duty.h);
//  - fixed rate: the gentlest settings that keep the rate (rate_settings.h);
//  - predict: the settings given.
// Each with its prediction and band, followability, and the thermal check
// of the cycle the axis runs with them (planner/vendor_cycle.h).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "shuttle/server/plan/plan_reports.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/v1/plan.pb.h"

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

// Fills `out` with `settings` and their prediction, followability and
// thermal check; `kind`, `binding` and `why` as given.
void FillRecommendation(const AnswerContext& context, const planner::VendorSettings& settings,
                        const planner::VendorPrediction& prediction, v1::RecommendationKind kind,
                        const planner::BindingConstraint& binding, const std::string& why,
                        v1::Recommendation& out);

// The recommendation beside a max-rate or stroke-for-rate plan whose
// settings are `plan.vendor_settings` (see the header comment).
void RecommendServoPlan(const AnswerContext& context, const planner::ServoPlan& plan,
                        v1::Recommendation& out);

// A fixed-rate goal's answer on `request`'s plan `plan`: refused with
// RateOutOfReachError when the motor cannot keep the rate at the stroke and
// profile (unless allow_shorter_stroke), else the gentlest settings that keep
// it, as the response's settings and its recommendation.
absl::Status AnswerFixedRate(const AnswerContext& context, const v1::FixedRateGoal& goal,
                             const planner::FixedRateRequest& request,
                             const planner::FixedRatePlan& plan, v1::PlanResponse& out);

// A max-rate goal with a duty: the highest rate that holds it replaces the
// max-rate plan `plan`'s settings, as the response's and its recommendation.
//
// `cycle` gets that rate's cycle as the axis runs it (for the reports).
absl::Status AnswerDuty(const AnswerContext& context, const v1::Duty& duty,
                        const planner::ServoPlan& plan, v1::PlanResponse& out,
                        planner::SampledTrajectory& cycle);

// [Hz] The highest rate at `stroke_m` that settings can be programmed for:
// the max-rate plan's predicted rate.
absl::StatusOr<double> MaxProgrammableRateHz(const AnswerContext& context, double stroke_m);
// [m] The longest stroke whose max-rate plan predicts at least `cycle_hz`
// (0 when none does).
absl::StatusOr<double> MaxProgrammableStrokeM(const AnswerContext& context, double cycle_hz);

// OUT_OF_RANGE naming `field`, with a v1::RateOutOfReach payload (carried
// into the google.rpc.Status details by ToGrpcStatus).
absl::Status RateOutOfReachError(const std::string& field, double requested_hz, double stroke_m,
                                 double max_cycle_hz_at_stroke, double max_stroke_m_at_rate,
                                 const std::string& reason);

// The type URL of a v1::RateOutOfReach payload.
std::string RateOutOfReachTypeUrl();

}  // namespace shuttle::server
