// The Plan use case: one goal on a resolved stage, planned once into a core
// result (plan_types.h). The numerics are the planner's; this decides which
// plans, reports and answer a goal gets. Errors name the request's fields
// (wire_paths.h: a path mapping, no proto).
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/planner/stage.h"
#include "shuttle/server/plan/plan_types.h"

namespace shuttle::server {

// The options and the envelope a Plan on `stage` shares (options already
// validated).
PreparedPlan PreparePlan(const planner::StageModel& stage, const planner::ServoOptions& options,
                         const ReportOptions& reports);

// Plans `call` on `stage` with `prepared` (from PreparePlan on that stage).
absl::StatusOr<PlanResult> RunPlan(const planner::StageModel& stage, const PreparedPlan& prepared,
                                   const PlanCall& call);

// Where a prediction's drive timing came from, when the request gave it.
const char* TimingSource(const planner::DriveTimingSettings& timing);

}  // namespace shuttle::server
