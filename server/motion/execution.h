// One motion on one axis, from the run record to the summary: shared by
// Execute and by executed Sweep points.
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/server/motion/execution_types.h"
#include "shuttle/server/motion/record_policy.h"
#include "shuttle/server/motion/stop_conditions.h"
#include "shuttle/server/service_context.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::server {

// Where a motion's events go. Neither call blocks the motion's loop:
// Send queues an event that must arrive (accepted, cycle, summary), TrySend
// drops a telemetry batch while the client is behind (it stays recorded).
// Both return false once the stream is gone (the motion then stops), and
// Send also once the client has stopped reading altogether.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual bool Send(ExecutionEvent event) = 0;
  // False: gone. `dropped` is set when the batch was left out.
  virtual bool TrySend(ExecutionEvent event, bool& dropped) = 0;
  // True once Send failed because the client stopped reading (it is still
  // connected), rather than because it went away.
  virtual bool ReaderStalled() const { return false; }
};

// Why a motion should stop early; set from another thread.
enum class StopCause : int { kNone = 0, kCancelled, kDeadline, kShutdown };

// [bytes] The longest idempotency key accepted.
inline constexpr size_t kMaxIdempotencyKeyBytes = 256;

// [s] How long a motion waits, after it has ended, for its record to close.
inline constexpr double kCloseWaitS = 2.0;

// The most cycles a run may ask for (a run may also be bounded by duration:
// StopConditions::max_duration_s).
inline constexpr int kMaxCycles = 1000000000;

// [bytes] Free space the run database's disk must have for a run to start.
inline constexpr uint64_t kMinFreeRecordBytes = 256 * 1024;

// [h] `free_bytes` [bytes] of disk as recording time on an axis, what
// DescribeStage and the metrics show: the default policy, kReferenceCycleHz
// cycles at the axis's telemetry rate [Hz] (1 kHz when it has none), past
// the reserve a run needs to start.
inline double FreeRecordingHours(uint64_t free_bytes, double telemetry_hz) {
  if (free_bytes <= kMinFreeRecordBytes) return 0.0;
  return HoursOfRecording(RecordPolicy{}, static_cast<double>(free_bytes - kMinFreeRecordBytes),
                          kReferenceCycleHz, telemetry_hz > 0 ? telemetry_hz : 1000.0);
}

// The request field a motion's settings came from.
enum class SettingsOrigin {
  kVendorSettings,  // given: ExecuteRequest.vendor_settings
  kPlan,            // planned: ExecuteRequest.plan (or a sweep's point)
};

struct ExecutionRequest {
  std::string axis;
  planner::VendorSettings settings;
  int cycles = 1;
  double telemetry_hz = 0.0;      // [Hz] 0 = the axis rate
  std::string request_json;       // for the run record
  std::string idempotency_key;
  // Where the settings came from; a settings error names that request field.
  SettingsOrigin settings_from = SettingsOrigin::kVendorSettings;
  bool stream_telemetry = true;   // false: summary and cycles only (sweeps)
  // The stage model that predicts the rate; unset: the axis's. The axis's
  // own limits (motor, travel) bound the settings either way.
  std::optional<planner::StageModel> model;
  // The axes' Stop counts when the request arrived: a Stop since then
  // refuses the motion before it moves (it ends STOPPED).
  StopSnapshot stops_at_arrival;
  RecordPolicy record;      // the raw telemetry the record keeps
  StopConditions stop_if;   // the limits checked at every cycle
  // Set to go on with an interrupted run: `cycles` are the ones it has left.
  struct Resume {
    std::string run_id;
    int64_t completed_cycles = 0;   // rows on disk: the new ones follow
    int64_t telemetry_samples = 0;  // samples on disk: the new ones follow
    int requested_cycles = 0;       // the run's own
    double motion_s = 0.0;          // [s] of motion in its earlier segments (its closed periods)
    // Its rows that a rate drift is measured against: the first and the
    // last drift_baseline_cycles (in order, none twice).
    std::vector<CycleCompleted> baseline_rows;
  };
  std::optional<Resume> resume;
};

// The drive timing an axis gives (read from its drive or configured; none
// when its backend does not say) with its calibration correction [ms]:
// what fills the timing a request leaves unset, for a motion on the axis or
// a Plan that names it.
planner::DriveTimingSettings AxisTiming(const hal::AxisDescription& axis,
                                        std::optional<double> correction_ms);

// Returns `settings` with the drive timing they leave unset taken from the
// axis (read from its drive or configured) and, when given, the axis's
// calibration correction [ms] (Calibration.overhead_correction_ms), as
// every prediction for a motion on that axis uses them.
planner::VendorSettings WithAxisTiming(const planner::VendorSettings& settings,
                                       const hal::AxisDescription& axis,
                                       std::optional<double> correction_ms = std::nullopt);

// Runs the motion: refuses (ABORTED busy, FAILED_PRECONDITION faulted or
// e-stopped or a record that would not fit on its disk, INVALID_ARGUMENT /
// OUT_OF_RANGE bad settings, record policy or stop conditions, UNAVAILABLE
// when the record cannot be created or its disk is nearly full) before anything
// moves; otherwise records the run, moves, streams, and returns the summary,
// recorded too, however the motion ends. A replayed idempotency key returns
// the recorded run without moving (an interrupted one with stop reason
// INTERRUPTED, ABORTED); the same key with another axis or request is
// refused (FAILED_PRECONDITION); concurrent requests with one key wait for
// the first's record, then replay it. If the record cannot be written
// (a full or stalled disk), the axis ramps to a stop and the summary's
// stop_reason is STORAGE.
absl::StatusOr<ExecutionSummary> RunExecution(ServiceContext& context,
                                              const ExecutionRequest& request, EventSink& sink,
                                              const std::atomic<int>& stop_cause);

// The status an Execute call ends with, given its summary.
absl::Status StatusOfSummary(const ExecutionSummary& summary);

}  // namespace shuttle::server
