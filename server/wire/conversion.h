// The one conversion layer between the wire (shuttle.v1) and the core:
// stage resolution with overrides, options, settings, enums and samples; a
// Plan's request and result (plan_wire.h); one motion's events and summary
// (conversion_execution.cc). A planner field error comes
// back with its base::FieldError re-rooted at the request field it came from
// (wire_paths.h), e.g. "max_rate.stroke_m"; ToGrpcStatus spells it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/server/config/catalog.h"
#include "shuttle/server/motion/execution_types.h"
#include "shuttle/server/motion/record_policy.h"
#include "shuttle/server/motion/stop_conditions.h"
#include "shuttle/server/plan/plan_types.h"
#include "shuttle/hal/axis.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/trajectory.h"
#include "shuttle/v1/execute.pb.h"
#include "shuttle/v1/plan.pb.h"
#include "shuttle/v1/runs.pb.h"
#include "shuttle/v1/stage.pb.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {

// The stage a request describes: the named stage (or `default_stage`), with
// every field the request sets applied over it; validated.
absl::StatusOr<planner::StageModel> ResolveStage(const v1::StageModel& wire, const Catalog& catalog,
                                                 const std::string& default_stage);

// The same over `base` (e.g. an axis's configured stage, load included):
// the named stage instead when the request names one; validated.
absl::StatusOr<planner::StageModel> ResolveStageOver(const v1::StageModel& wire,
                                                     const Catalog& catalog,
                                                     const planner::StageModel& base);

// The values a request's custom stage (one that sets any field over its
// base) leaves to its base stage `stage.name` among those the answers are
// sensitive to: damping, screw efficiency, rail friction, torque floor,
// coupling inertia, platform mass. Empty for a stage the request only names.
std::vector<Assumption> CustomStageAssumptions(const v1::StageModel& wire,
                                               const planner::StageModel& stage);

// The planner options of a request; validated.
absl::StatusOr<planner::ServoOptions> ToServoOptions(const v1::PlanOptions& wire);

// The wire form of a resolved stage (for DescribeStage).
v1::StageModel ToWire(const planner::StageModel& stage);
v1::VendorSettings ToWire(const planner::VendorSettings& settings);
// The planner's and the HAL's enums as the wire's (every value maps; a new
// core value without a wire one is a compile warning in the switch).
v1::Limit ToWire(planner::Limit limit);
v1::Branch ToWire(planner::Branch branch);
v1::PlannerMode ToWire(planner::PlannerMode mode);
v1::CurveSource ToWire(planner::CurveSource source);
v1::AxisState ToWire(hal::AxisState state);
// A telemetry sample; its alert bits are the wire's AlertBit values.
v1::TelemetrySample ToWire(const hal::AxisSample& sample);
planner::VendorSettings FromWire(const v1::VendorSettings& wire);

// One motion (execution_types.h), in conversion_execution.cc. FromWire reads
// a recorded summary back (a replayed idempotency key).
v1::StopReason ToWire(StopReason reason);
StopReason FromWire(v1::StopReason reason);
std::optional<hal::AxisState> FromWire(v1::AxisState state);  // unset: UNSPECIFIED
v1::ExecuteSummary ToWire(const ExecutionSummary& summary);
ExecutionSummary FromWire(const v1::ExecuteSummary& wire);
v1::ExecuteEvent ToWire(const ExecutionEvent& event);
v1::CycleCompleted ToWire(const CycleCompleted& cycle);
std::vector<v1::TelemetrySample> ToWire(const std::vector<hal::AxisSample>& samples);
// An ExecuteRequest's record policy and stop conditions, 0 fields set to
// their defaults (checked by the motion: ValidateRecordPolicy,
// ValidateStopConditions).
RecordPolicy FromWire(const v1::RecordPolicy& wire);
StopConditions FromWire(const v1::StopConditions& wire);
// The run state a stop reason is recorded as.
v1::RunState RunStateOf(StopReason reason);
// Sets the prediction's band, per-move overhead and drive timing on `out`;
// `source` says where the timing came from.
void FillDriveOverhead(const planner::VendorPrediction& prediction, const std::string& source,
                       v1::PlanResponse& out);

planner::ProfileShape ToShape(v1::ProfileShape shape);

void FillTrajectory(const planner::SampledTrajectory& trajectory, v1::Trajectory* out);
void FillBinding(const planner::BindingConstraint& binding, v1::Binding* out);

}  // namespace shuttle::server
