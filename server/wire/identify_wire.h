// An Identify on the wire and in the core: the request, checked field by
// field, into an IdentifyCall; the result onto the wire. Conversions only.
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/server/plan/identify_types.h"
#include "shuttle/v1/identify.pb.h"

namespace shuttle::server {

// Errors name the request field (run_id, half_window, min_speed_fraction,
// ...). `motion_of` reads what a recorded run ran.
absl::StatusOr<IdentifyCall> IdentifyCallFromWire(const v1::IdentifyRequest& request,
                                                  RecordedMotion motion_of);

void ToWire(const IdentifyResult& result, v1::IdentifyResponse& out);

}  // namespace shuttle::server
