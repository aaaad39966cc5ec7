// A Plan on the wire and in the core: the request's goal and options into a
// PlanCall and the report models, a PlanResult (and its recommendation and
// reports) into a PlanResponse, and the core's rate-out-of-reach refusal
// into its shuttle.v1.RateOutOfReach detail. Conversions only.
#pragma once

#include "absl/status/statusor.h"
#include "google/rpc/error_details.pb.h"
#include "shuttle/planner/motor.h"
#include "shuttle/server/plan/plan_on_axis.h"
#include "shuttle/server/plan/plan_types.h"
#include "shuttle/v1/plan.pb.h"

namespace shuttle::server {

// The request's goal (and what it asks to omit), with `detail`. A goal not
// set is the use case's to refuse (std::monostate).
PlanCall FromWire(const v1::PlanRequest& request, PlanDetail detail);

// The report models as the request gives them (unvalidated).
ReportRequest ReportRequestFromWire(const v1::PlanOptions& wire);

// Reads and validates the report options; errors name "options.<field>".
// Values the request leaves unset come from `motor`'s facts when it has
// them, else the planner's placeholders.
absl::StatusOr<ReportOptions> ToReportOptions(const v1::PlanOptions& wire,
                                              const planner::MotorModel* motor = nullptr);

// The Plan's options from the wire, validated; report models the request
// leaves unset come from `motor`'s facts (the plan's stage's motor).
absl::StatusOr<PlanOptions> PlanOptionsFromWire(const v1::PlanOptions& options,
                                                const planner::MotorModel& motor);

// The axis the request plans for ("" for none); INVALID_ARGUMENT `stage`
// when it also gives a stage (the axis's own stage plans it).
absl::StatusOr<std::string> PlanAxisOf(const v1::PlanRequest& request);

// What a plan for an axis took from it, into PlanResponse.axis.
void ToWire(const PlanAxis& axis, v1::PlanAxis& out);
// The same into `out.axis`, and `out.drive_overhead.source` naming the axis
// (and its calibration) where `options` gave no drive timing.
void ToWire(const PlanAxis& axis, const v1::PlanOptions& options, v1::PlanResponse& out);

// Puts `result` in `out` (cleared by the caller; it may live on an arena).
void ToWire(const PlanResult& result, v1::PlanResponse& out);
v1::PlanResponse ToWire(const PlanResult& result);
void ToWire(const Recommendation& recommendation, v1::Recommendation& out);

// The shuttle.v1.RateOutOfReach detail of a status the core refused with
// RateOutOfReachError (plan/rate_out_of_reach.h), added to `rich`.
void AddRateOutOfReachDetail(const absl::Status& status, google::rpc::Status& rich);

// The type URL of a v1::RateOutOfReach detail.
std::string RateOutOfReachTypeUrl();

}  // namespace shuttle::server
