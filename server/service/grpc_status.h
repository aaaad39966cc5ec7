// Turns absl::Status into grpc::Status with a google.rpc.BadRequest detail
// naming the field, as the contract promises (proto/shuttle/v1/motion.proto).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "grpcpp/support/status.h"
#include "shuttle/server/wire/rich_status.h"

namespace shuttle::server {

// Maps the code one to one and, for INVALID_ARGUMENT and OUT_OF_RANGE,
// attaches a BadRequest field violation. The field is the status's
// base::FieldError path (re-rooted at the request by the conversion layer,
// wire_paths.h), spelled as the wire does; the message is rebuilt from the
// field error in that spelling. A status without a field error gets a
// violation with no field and keeps its message.
grpc::Status ToGrpcStatus(const absl::Status& status);

// [bytes] The longest status message sent; a longer one is cut.
inline constexpr size_t kMaxStatusMessageBytes = kMaxRichStatusMessageBytes;

}  // namespace shuttle::server
