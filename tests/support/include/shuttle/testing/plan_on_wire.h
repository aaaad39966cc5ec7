// A Plan as the service runs it, for tests and benchmarks that hold a
// request: its options from the wire, the use case, its result onto the wire.
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/server/plan/plan.h"
#include "shuttle/server/wire/plan_wire.h"

namespace shuttle::testing {

inline absl::StatusOr<v1::PlanResponse> PlanOnWire(
    const planner::StageModel& stage, const v1::PlanRequest& request,
    server::PlanDetail detail = server::PlanDetail::kFull) {
  absl::StatusOr<server::PlanOptions> options =
      server::PlanOptionsFromWire(request.options(), stage.motor);
  if (!options.ok()) return options.status();
  absl::StatusOr<server::PlanResult> result = server::RunPlan(
      stage, server::PreparePlan(stage, *options), server::FromWire(request, detail));
  if (!result.ok()) return result.status();
  return server::ToWire(*result);
}

}  // namespace shuttle::testing
