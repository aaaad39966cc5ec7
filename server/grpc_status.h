// Turns absl::Status into grpc::Status with a google.rpc.BadRequest detail
// naming the field, as the contract promises (proto/shuttle/v1/motion.proto).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "grpcpp/support/status.h"

namespace shuttle::server {

// Maps the code one to one and, for INVALID_ARGUMENT and OUT_OF_RANGE,
// attaches a BadRequest field violation. The field is the message's text
// before " = " or ": " (the planner's and HAL's "field = value: why"
// convention), prefixed with `field_prefix` (e.g. "max_rate.") unless it
// already starts with it.
grpc::Status ToGrpcStatus(const absl::Status& status, const std::string& field_prefix = "");

// Returns `value` fit to quote in an error message: a value of more than
// 64 bytes is cut there and its length said, so no request string can make
// a status too large for its trailers.
std::string Quote(const std::string& value);

// [bytes] The longest status message sent; a longer one is cut.
inline constexpr size_t kMaxStatusMessageBytes = 2048;

// Returns `status` with `message` instead of its own, its payloads kept.
absl::Status WithMessage(const absl::Status& status, absl::string_view message);

// The field a status message names, or "" if it names none.
std::string FieldOf(const absl::Status& status);

}  // namespace shuttle::server
