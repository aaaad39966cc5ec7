// Requests as they arrive: bytes. Every method's handler receives its
// request unparsed (gRPC's raw callback methods), so nothing on gRPC's own
// threads parses a message: a handler checks the caller's role and the
// request's size against its method's real bound there, and the request is
// parsed where its work runs (a request pool, a stream's thread), then
// checked for enum values this server does not know.
#pragma once

#include <cstddef>

#include "absl/status/status.h"
#include "google/protobuf/message.h"
#include "grpcpp/support/byte_buffer.h"

namespace shuttle::server {

// The most bytes a valid request of a method can hold, with why.
struct RequestBound {
  const char* method;      // "Plan"
  size_t max_bytes;        // [bytes]
};

// The bounds of the methods (request_bytes.cc says what each allows).
extern const RequestBound kPlanBound;
extern const RequestBound kExecuteBound;
extern const RequestBound kSweepBound;
extern const RequestBound kCalibrateBound;
// The rest name an axis or a run and a few options.
extern const RequestBound kStopBound;
extern const RequestBound kDescribeStageBound;
extern const RequestBound kGetRunBound;
extern const RequestBound kListRunsBound;
extern const RequestBound kIdentifyBound;
extern const RequestBound kListCalibrationsBound;

// INVALID_ARGUMENT when `request` holds more bytes than any valid request
// of the method can (a request that large cannot be right, whatever its
// content); nothing is parsed.
absl::Status CheckRequestSize(const grpc::ByteBuffer& request, const RequestBound& bound);

// Parses `request` into `out`, then refuses (INVALID_ARGUMENT naming the
// field, as the wire spells it) an enum value that `out`'s schema does not
// define, anywhere in the message.
absl::Status ParseRequest(const grpc::ByteBuffer& request, google::protobuf::Message& out);

// INVALID_ARGUMENT naming the first enum field (e.g. "max_rate.profile",
// "options.mode", "kind") whose value is not one of its enum's.
absl::Status CheckEnumValues(const google::protobuf::Message& message);

// Serializes a response or stream message for gRPC to send.
grpc::ByteBuffer ToByteBuffer(const google::protobuf::Message& message);

}  // namespace shuttle::server
