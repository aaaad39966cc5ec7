// One motion on one axis, from the run record to the summary: shared by
// Execute and by executed Sweep points.
#pragma once

#include <atomic>
#include <string>

#include "absl/status/statusor.h"
#include "service_context.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/v1/execute.pb.h"

namespace shuttle::server {

// Where a motion's events go. Send blocks while the client is behind and
// returns false once the stream is gone (the motion then stops).
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual bool Send(v1::ExecuteEvent event) = 0;
};

// Why a motion should stop early; set from another thread.
enum class StopCause : int { kNone = 0, kCancelled, kDeadline, kShutdown };

struct ExecutionRequest {
  std::string axis;
  planner::VendorSettings settings;
  int cycles = 1;
  double telemetry_hz = 0.0;      // [Hz] 0 = the axis rate
  std::string request_json;       // for the run record
  std::string idempotency_key;
  bool stream_telemetry = true;   // false: summary and cycles only (sweeps)
};

// Runs the motion: refuses (ABORTED busy, FAILED_PRECONDITION faulted or
// e-stopped, INVALID_ARGUMENT / OUT_OF_RANGE bad settings) before anything
// moves; otherwise records the run, moves, streams, and returns the summary,
// recorded too, however the motion ends. A replayed idempotency key returns
// the recorded run without moving.
absl::StatusOr<v1::ExecuteSummary> RunExecution(ServiceContext& context,
                                                const ExecutionRequest& request, EventSink& sink,
                                                const std::atomic<int>& stop_cause);

// The status an Execute call ends with, given its summary.
absl::Status StatusOfSummary(const v1::ExecuteSummary& summary);

}  // namespace shuttle::server
