// The core's words for one motion: what it reports while it runs and how it
// ended. The execution steps speak only these; the wire's (execute.proto)
// are made from them in the conversion layer (conversion.h) alone.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "shuttle/hal/axis.h"
#include "shuttle/hal/axis_sample.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::server {

// Why a motion ended.
enum class StopReason {
  kUnspecified,  // a record that does not say (written before stop reasons)
  kCompleted,
  kCancelled,  // the client cancelled or went away
  kDeadline,   // the call's deadline passed
  kStopped,    // an operator's Stop
  kFault,      // the axis faulted (its alerts say how)
  kEStop,
  kShutdown,  // the server shut down
  kStorage,   // the run record could not be written
  kError,     // anything else (the detail says what)
  kInterrupted,  // the server stopped while it ran (found in its record)
  kLimit,        // a stop condition crossed (ExecutionSummary::limit)
};

// The reason's label, as the wire's StopReason labels it (enum_label.h):
// "completed", "estop", ...
inline const char* StopReasonLabel(StopReason reason) {
  switch (reason) {
    case StopReason::kUnspecified: return "unspecified";
    case StopReason::kCompleted: return "completed";
    case StopReason::kCancelled: return "cancelled";
    case StopReason::kDeadline: return "deadline";
    case StopReason::kStopped: return "stopped";
    case StopReason::kFault: return "fault";
    case StopReason::kEStop: return "estop";
    case StopReason::kShutdown: return "shutdown";
    case StopReason::kStorage: return "storage";
    case StopReason::kError: return "error";
    case StopReason::kInterrupted: return "interrupted";
    case StopReason::kLimit: return "limit";
  }
  return "unspecified";
}

// Copies the rate a motion is predicted to run at [Hz], its band [Hz] and
// the drive overhead in it [ms] between the types that carry them and name
// them alike: planner::VendorPrediction, AcceptedMotion, ExecutionSummary,
// a sweep's SweepPoint.
template <typename From, typename To>
void CopyPredictedRate(const From& from, To& to) {
  to.predicted_cycle_hz = from.predicted_cycle_hz;
  to.predicted_cycle_hz_low = from.predicted_cycle_hz_low;
  to.predicted_cycle_hz_high = from.predicted_cycle_hz_high;
  to.per_move_overhead_ms = from.per_move_overhead_ms;
}

// The motion was accepted: what runs, and the rate predicted for it.
struct AcceptedMotion {
  std::string run_id;
  std::string axis;
  double predicted_cycle_hz = 0.0;          // [Hz]
  double predicted_cycle_hz_low = 0.0;      // [Hz] the prediction's band
  double predicted_cycle_hz_high = 0.0;     // [Hz]
  double per_move_overhead_ms = 0.0;        // [ms] the drive's, in the prediction
  planner::VendorSettings vendor_settings;  // with the drive timing predicted with
  bool replayed = false;                    // an earlier run with the same idempotency key
};

// Samples numbered from `first_index` in the run (decimated as asked).
struct TelemetryBatch {
  int64_t first_index = 0;
  std::vector<hal::AxisSample> samples;
};

// One cycle of a motion, reduced to what a wear test watches (one row of
// the record's cycle table, tens of bytes, beside the sparse raw
// telemetry). Cycle k runs from its outward mid-stroke crossing (in the
// middle of its outward move) to the next one, so it holds the cycle's far
// turning point and its return (hal/cycle_meter.h); the motion's last
// cycle is closed by the motion's end instead.
struct CycleCompleted {
  int cycle = 0;                       // 1-based
  double period_s = 0.0;               // [s] crossing to the next; 0: closed by the motion's end
  double start_time_s = 0.0;           // [s] its outward mid-stroke crossing, axis clock
  double min_position_m = 0.0;         // [m] the turning points: the return's end
  double max_position_m = 0.0;         // [m] the outward move's end
  double peak_speed_m_s = 0.0;         // [m/s] the largest |velocity|
  double peak_torque_n_m = 0.0;        // [N m] the largest |torque|
  double rms_torque_n_m = 0.0;         // [N m] over the cycle's samples
  double rms_speed_m_s = 0.0;          // [m/s] RMS velocity over the cycle's samples
  double max_following_error_m = 0.0;  // [m] the largest |commanded - measured|
  uint32_t alerts = 0;                 // hal::AxisAlert bits seen in the cycle
};

// The stop condition that ended a motion (motion/stop_conditions.h).
struct LimitCrossed {
  std::string limit;  // the condition's field: "rate_drift_fraction", "max_duration_s", ...
  double value = 0.0;  // what was measured, in the field's unit
  double bound = 0.0;  // the condition's value
  int64_t cycle = 0;   // the cycle whose row crossed it (the one in progress for a duration)
  // For a rate drift: the two windows' mean rates [Hz] and their length.
  double baseline_hz = 0.0;
  double recent_hz = 0.0;
  int64_t window_cycles = 0;
  // For an RMS torque over the rated one: the last cycle's [N m].
  double rms_torque_n_m = 0.0;
  double rated_torque_n_m = 0.0;
};

// How a motion went: predicted against measured, and how it ended.
struct ExecutionSummary {
  std::string run_id;
  std::string axis;
  double measured_cycle_hz = 0.0;        // [Hz] from telemetry
  double predicted_cycle_hz = 0.0;       // [Hz]
  double predicted_cycle_hz_low = 0.0;   // [Hz]
  double predicted_cycle_hz_high = 0.0;  // [Hz]
  double per_move_overhead_ms = 0.0;     // [ms]
  double rate_error = 0.0;               // (measured - predicted) / predicted; 0 unmeasured
  int completed_cycles = 0;
  int requested_cycles = 0;
  StopReason stop_reason = StopReason::kUnspecified;
  std::string detail;
  double max_following_error_m = 0.0;        // [m] |commanded - measured|
  double peak_torque_n_m = 0.0;              // [N m]
  int64_t telemetry_samples = 0;             // stored in the record
  int64_t telemetry_dropped = 0;             // lost by the axis's channel
  int64_t telemetry_not_streamed = 0;        // stored, but left out of a slow client's stream
  std::optional<hal::AxisState> axis_state;  // after the run; unset: the record does not say
  uint32_t alerts = 0;                       // hal::AxisAlert bits, after the run
  std::string record_error;                  // set when the record could not be written in full
  planner::VendorSettings vendor_settings;   // what ran, with the timing predicted with
  std::optional<LimitCrossed> limit;          // set when stop_reason is kLimit
};

// One event of a running motion, in the order a client sees them: accepted,
// then telemetry and cycles, then the summary.
using ExecutionEvent =
    std::variant<AcceptedMotion, TelemetryBatch, CycleCompleted, ExecutionSummary>;

}  // namespace shuttle::server
