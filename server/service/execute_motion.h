// What an ExecuteRequest asks to run: its vendor settings as given, or its
// plan (max_rate, stroke_for_rate, predict, fixed_rate) converted and
// planned over the axis's stage by the execution policy.
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/server/motion/execution_policy.h"
#include "shuttle/server/service_context.h"
#include "shuttle/v1/execute.pb.h"

namespace shuttle::server {

// Errors name the request field ("plan...", "vendor_settings...", "motion").
absl::StatusOr<MotionSpec> MotionOf(ServiceContext& context, const v1::ExecuteRequest& request);

}  // namespace shuttle::server
