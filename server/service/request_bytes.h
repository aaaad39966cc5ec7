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
#include "shuttle/planner/motor.h"

namespace shuttle::server {

// The most bytes a valid request of a method can hold, with why.
struct RequestBound {
  const char* method;      // "Plan"
  size_t max_bytes;        // [bytes]
};

// [bytes] A stage at its bounds: two curves of kMaxCurvePoints points (two
// doubles and their tags, 20 bytes a point with its framing), names of
// 256 bytes, a dozen scalars; with room for the motor's notes text.
inline constexpr size_t kStageBytes = 2 * planner::kMaxCurvePoints * 20 + 16 * 1024;
// [bytes] A request that names an axis or a run (256 bytes at most) and a
// few options.
inline constexpr size_t kSmallRequestBytes = 8 * 1024;

// The bounds of the methods: a new method adds its line here.
// A plan: its stage, goal and options, with room to spare.
inline constexpr RequestBound kPlanBound{"Plan", kStageBytes + 16 * 1024};
// An Execute: a plan, or vendor settings, and a 256-byte idempotency key.
inline constexpr RequestBound kExecuteBound{"Execute", kStageBytes + 32 * 1024};
// A Sweep: 100,000 strokes and 100,000 loads (8 bytes each, packed) beside
// a stage, some motor names and its options (plan/sweep_types.h's bounds).
inline constexpr RequestBound kSweepBound{"Sweep", 2 * 100000 * 8 + kStageBytes + 256 * 1024};
// A Calibrate: settings, a measured rate, up to 1,000 strokes and a stage.
inline constexpr RequestBound kCalibrateBound{"Calibrate", kStageBytes + 32 * 1024};
inline constexpr RequestBound kStopBound{"Stop", kSmallRequestBytes};
inline constexpr RequestBound kDescribeStageBound{"DescribeStage", kSmallRequestBytes};
inline constexpr RequestBound kGetRunBound{"GetRun", kSmallRequestBytes};
inline constexpr RequestBound kListRunsBound{"ListRuns", kSmallRequestBytes};
inline constexpr RequestBound kListCyclesBound{"ListCycles", kSmallRequestBytes};
inline constexpr RequestBound kWatchRunBound{"WatchRun", kSmallRequestBytes};
inline constexpr RequestBound kIdentifyBound{"Identify", kSmallRequestBytes};
inline constexpr RequestBound kListCalibrationsBound{"ListCalibrations", kSmallRequestBytes};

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
