// What an ExecuteRequest asks to run: its vendor settings as given, or its
// plan (max_rate, stroke_for_rate, predict, fixed_rate) converted and
// planned over the axis's stage by the execution policy.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/server/plan/execution_policy.h"
#include "shuttle/server/service_context.h"
#include "shuttle/v1/execute.pb.h"

namespace shuttle::server {

// Errors name the request field ("plan...", "vendor_settings...", "motion").
absl::StatusOr<MotionSpec> MotionOf(ServiceContext& context, const v1::ExecuteRequest& request);

// The ExecutionRequest that goes on with an interrupted run
// (ExecuteRequest.resume_run_id): its recorded settings (resolved, with
// their drive timing), axis, telemetry rate, record policy and limits, for
// the cycles it has left. NOT_FOUND for an unknown run; FAILED_PRECONDITION
// for one that is not interrupted or has no cycle left; INVALID_ARGUMENT
// when the request also gives a motion or cycles.
absl::StatusOr<ExecutionRequest> ResumedExecution(ServiceContext& context,
                                                  const v1::ExecuteRequest& request,
                                                  const StopSnapshot& stops);

// What a recorded run ran, from the ExecuteRequest its record keeps as
// JSON (plan/identify_types.h RecordedMotion); DATA_LOSS when it cannot be
// read.
absl::StatusOr<MotionSpec> MotionOfRecordedRequest(ServiceContext& context,
                                                   const std::string& request_json);

}  // namespace shuttle::server
