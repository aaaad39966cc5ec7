// One execution policy, for Execute and for executed Sweep points: what a
// planned motion runs (the plan's recommendation, else its own settings),
// the axis limit the plan keeps clear of, and the request the motion core
// (execution.h) runs. Core types only.
#pragma once

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/server/motion/axis_registry.h"
#include "shuttle/server/motion/execution.h"
#include "shuttle/server/plan/plan_types.h"

namespace shuttle::server {

// What a motion runs, and the stage model that predicts it.
struct MotionSpec {
  planner::VendorSettings settings;
  // The plan's stage with its overrides (e.g. identified values); unset for
  // raw vendor settings: the axis's stage predicts them.
  std::optional<planner::StageModel> model;
  SettingsOrigin origin = SettingsOrigin::kVendorSettings;
};

// Raw vendor settings, as given.
MotionSpec GivenMotion(const planner::VendorSettings& settings);

// A plan for a motion on `axis` keeps its recommendation clear of the
// axis's own tracking limit [counts], unless the request set a limit.
// INVALID_ARGUMENT options.tracking_limit_counts if the axis's is out of
// the range a request may give.
absl::Status KeepClearOfAxisLimit(const AxisEntry& axis, ReportOptions& reports);

// Plans `call` on `stage` (over the axis's own stage) for a motion on
// `axis`: the answer only, without trajectories, and what it runs. Errors
// name the plan's own fields; the caller puts them under its request's.
absl::StatusOr<MotionSpec> PlannedMotion(const AxisEntry& axis, const planner::StageModel& stage,
                                         PreparedPlan prepared, PlanCall call);

// The motion core's request to run `spec` `cycles` times on `axis`;
// `stops_at_arrival`: the axes' Stop counts when the request arrived.
ExecutionRequest MotionRequest(const std::string& axis, MotionSpec spec, int cycles,
                               const StopSnapshot& stops_at_arrival);

}  // namespace shuttle::server
