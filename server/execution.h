// One motion on one axis, from the run record to the summary: shared by
// Execute and by executed Sweep points.
#pragma once

#include <atomic>
#include <optional>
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
  // The stage model that predicts the rate; unset: the axis's. The axis's
  // own limits (motor, travel) bound the settings either way.
  std::optional<planner::StageModel> model;
};

// Runs the motion: refuses (ABORTED busy, FAILED_PRECONDITION faulted or
// e-stopped, INVALID_ARGUMENT / OUT_OF_RANGE bad settings) before anything
// moves; otherwise records the run, moves, streams, and returns the summary,
// recorded too, however the motion ends. A replayed idempotency key returns
// the recorded run without moving.
absl::StatusOr<v1::ExecuteSummary> RunExecution(ServiceContext& context,
                                                const ExecutionRequest& request, EventSink& sink,
                                                const std::atomic<int>& stop_cause);

// What an ExecuteRequest asks for: its vendor settings, given or planned
// (max_rate, stroke_for_rate, predict), and the stage model they were
// planned with.
struct MotionSpec {
  planner::VendorSettings settings;
  // The plan's stage with its overrides (e.g. identified values); unset for
  // raw vendor settings: the axis's stage predicts them.
  std::optional<planner::StageModel> model;
};
// Errors name the request field.
absl::StatusOr<MotionSpec> MotionFor(ServiceContext& context, const v1::ExecuteRequest& request);

// The status an Execute call ends with, given its summary.
absl::Status StatusOfSummary(const v1::ExecuteSummary& summary);

}  // namespace shuttle::server
