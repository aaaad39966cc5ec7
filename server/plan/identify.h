// Identify: fit I_eff, b and tau_c to a recorded run's telemetry, and
// predict the run's vendor settings with the fitted and the configured
// models against the measured rate.
#pragma once

#include <functional>

#include "absl/status/statusor.h"
#include "shuttle/server/plan/identify_types.h"
#include "shuttle/server/service_context.h"

namespace shuttle::server {

// Errors: NOT_FOUND for an unknown run or an axis no longer served,
// FAILED_PRECONDITION for a run still running, without telemetry, or whose
// fit is not physical, INVALID_ARGUMENT half_window when its smoothing of
// the run would cost too much; CANCELLED once `cancelled()` says so while
// the telemetry is read.
absl::StatusOr<IdentifyResult> RunIdentify(ServiceContext& context, const IdentifyCall& call,
                                           const std::function<bool()>& cancelled);

}  // namespace shuttle::server
