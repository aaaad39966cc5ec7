// absl::Status -> google.rpc.Status: the code, the message in the wire's
// spelling, and for INVALID_ARGUMENT and OUT_OF_RANGE a google.rpc.BadRequest
// naming the field (and the RateOutOfReach of a rate out of reach beside
// it). What a failed call sends (service/grpc_status.h) and what a failed
// Sweep point carries (SweepPoint.status).
#pragma once

#include <cstddef>

#include "absl/status/status.h"
#include "google/rpc/error_details.pb.h"

namespace shuttle::server {

// [bytes] The longest status message sent; a longer one is cut.
inline constexpr size_t kMaxRichStatusMessageBytes = 2048;

// `status` (not OK) as google.rpc.Status; its details are empty unless the
// code is INVALID_ARGUMENT or OUT_OF_RANGE.
google::rpc::Status RichStatus(const absl::Status& status);

}  // namespace shuttle::server
