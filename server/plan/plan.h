// The Plan use case: one goal on a resolved stage, planned once into a core
// result (plan_types.h). The numerics are the planner's; this decides which
// plans, reports and answer a goal gets. Errors name the request's fields
// (wire_paths.h: a path mapping, no proto).
#pragma once

#include <optional>

#include "absl/status/statusor.h"
#include "shuttle/planner/stage.h"
#include "shuttle/server/plan/plan_types.h"

namespace shuttle::server {

// The options and the envelope a Plan on `stage` shares (options already
// validated).
PreparedPlan PreparePlan(const planner::StageModel& stage, const planner::ServoOptions& options,
                         const ReportOptions& reports);
inline PreparedPlan PreparePlan(const planner::StageModel& stage, const PlanOptions& options) {
  return PreparePlan(stage, options.servo, options.reports);
}

// The report models of `request`: what it leaves unset comes from `motor`'s
// facts when it has them (and `motor` is given), else the planner's
// placeholders, each said in the source strings. Errors name
// "options.<field>".
absl::StatusOr<ReportOptions> ReportOptionsFor(const ReportRequest& request,
                                               const planner::MotorModel* motor);

// Plans `call` on `stage` with `prepared` (from PreparePlan on that stage).
absl::StatusOr<PlanResult> RunPlan(const planner::StageModel& stage, const PreparedPlan& prepared,
                                   const PlanCall& call);

// What to program from a plan, with its prediction.
struct SettingsToProgram {
  planner::VendorSettings settings;
  planner::VendorPrediction prediction;
};
// The plan's recommendation when it made one, else its own settings; unset
// when it has neither (a paper-columns-only fixed rate).
std::optional<SettingsToProgram> ToProgram(const PlanResult& result);

// Where a prediction's drive timing came from, when the request gave it.
const char* TimingSource(const planner::DriveTimingSettings& timing);

}  // namespace shuttle::server
