// Identify: fit I_eff, b and tau_c to a recorded run's telemetry, and
// predict the run's vendor settings with the fitted and the configured
// models against the measured rate.
#pragma once

#include <functional>

#include "absl/status/statusor.h"
#include "shuttle/server/service_context.h"
#include "shuttle/v1/identify.pb.h"

namespace shuttle::server {

// Errors: INVALID_ARGUMENT for bad options (naming the field), NOT_FOUND for
// an unknown run or an axis no longer served, FAILED_PRECONDITION for a run
// still running, without telemetry, or whose fit is not physical;
// CANCELLED once `cancelled()` says so while the telemetry is read.
absl::StatusOr<v1::IdentifyResponse> RunIdentify(ServiceContext& context,
                                                 const v1::IdentifyRequest& request,
                                                 const std::function<bool()>& cancelled);

}  // namespace shuttle::server
