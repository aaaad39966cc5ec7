// The execution policy shared by Execute and executed Sweep points.
#include "shuttle/server/plan/execution_policy.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/server/plan/plan.h"

namespace shuttle::server {

MotionSpec GivenMotion(const planner::VendorSettings& settings) {
  return MotionSpec{settings, std::nullopt, SettingsOrigin::kVendorSettings};
}

absl::Status KeepClearOfAxisLimit(const AxisEntry& axis, ReportOptions& reports) {
  if (reports.tracking_limit_from_request) return absl::OkStatus();
  const double limit_counts = axis.axis->Describe().tracking_limit_counts;
  if (!(limit_counts > 0.0)) return absl::OkStatus();  // the axis does not say
  if (limit_counts > kMaxTrackingLimitCounts) {
    return base::InvalidField("options.tracking_limit_counts", limit_counts,
                              "must be in (0, 1e9]");
  }
  reports.tracking_limit_counts = limit_counts;
  reports.tracking_limit_source = absl::StrCat("axis '", axis.name, "'");
  return absl::OkStatus();
}

absl::StatusOr<MotionSpec> PlannedMotion(const AxisEntry& axis, const planner::StageModel& stage,
                                         PreparedPlan prepared, PlanCall call) {
  SHUTTLE_RETURN_IF_ERROR(KeepClearOfAxisLimit(axis, prepared.reports));
  call.detail = PlanDetail::kAnswer;
  call.omit_trajectory = true;
  SHUTTLE_ASSIGN_OR_RETURN(const PlanResult result, RunPlan(stage, prepared, call));
  std::optional<SettingsToProgram> program = ToProgram(result);
  if (!program.has_value()) return absl::InternalError("the plan gave no settings to run");
  return MotionSpec{std::move(program->settings), stage, SettingsOrigin::kPlan};
}

ExecutionRequest MotionRequest(const std::string& axis, MotionSpec spec, int cycles,
                               const StopSnapshot& stops_at_arrival) {
  ExecutionRequest run;
  run.axis = axis;
  run.settings = std::move(spec.settings);
  run.model = std::move(spec.model);
  run.settings_from = spec.origin;
  run.cycles = cycles;
  run.stops_at_arrival = stops_at_arrival;
  return run;
}

}  // namespace shuttle::server
