// The steps of one Execute (execution.h RunExecution), apart so that each
// can be run and checked in-process:
//
//   PrepareMotion   lease the axis, check the settings against it, enable
//                   it, predict the rate: nothing is recorded or moves yet
//   (the record)    RunExecution creates the run record, then starts the move
//   StreamMotion    read telemetry until the axis stops: record what the
//                   record policy keeps and every cycle's row, stream what
//                   is stored, check the stop conditions at every cycle,
//                   stop the axis on a limit, cancel, deadline, shutdown or
//                   a failing disk
//   EndOfMotion     why it ended, from the loop's own reason and the axis
//   FinishSummary   the measured half of the summary
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "shuttle/server/motion/cycle_reducer.h"
#include "shuttle/server/motion/execution.h"
#include "shuttle/server/motion/execution_types.h"
#include "shuttle/server/records/record_writer.h"
#include "shuttle/server/service_context.h"
#include "shuttle/hal/axis.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::server {

// A motion that holds its axis, enabled, with its settings checked and its
// rate predicted.
struct PreparedMotion {
  explicit PreparedMotion(AxisLease held) : lease(std::move(held)) {}
  AxisLease lease;
  int64_t operator_stops_before = 0;  // an operator's Stop after this stops the motion
  hal::VendorMove move;
  planner::VendorSettings predicted_settings;  // with the axis's drive timing
  planner::VendorPrediction prediction;
  hal::AxisStatus before;  // the axis just before the move
  double axis_hz = 0.0;    // [Hz] the axis's telemetry rate
};

// Refuses (naming the request field) before anything is recorded or moves:
// bad cycles or telemetry rate, an unknown or busy axis, settings the motor
// or the axis does not take, an axis that is not ready once enabled.
absl::StatusOr<PreparedMotion> PrepareMotion(ServiceContext& context,
                                             const ExecutionRequest& request);

// Why a motion ended, and the words for it.
struct StopOutcome {
  StopReason reason = StopReason::kUnspecified;
  std::string detail;
};

// What the loop saw of a motion.
struct MotionTrace {
  // A motion out from `start_m` [m] by `stroke_m` [m] and back, its cycles
  // numbered from `cycle_offset` + 1.
  MotionTrace(double start_m, double stroke_m, int64_t cycle_offset = 0)
      : cycles(start_m, stroke_m, cycle_offset) {}
  std::optional<StopOutcome> stop;  // set when the loop asked the axis to stop
  std::optional<LimitCrossed> limit;  // the stop condition that stopped it, if one did
  int64_t events = 0;  // events whose windows the record kept (the end included)
  hal::AxisStatus final_status;     // the axis once its motion ended
  CycleReducer cycles;  // the cycles' rows, streamed and recorded as they close
  double max_following_error_m = 0.0;  // [m] |commanded - measured|
  double peak_torque_n_m = 0.0;        // [N m]
  int64_t not_streamed = 0;            // recorded samples left out of the stream
  bool stream_alive = true;            // the client still reads
  // Telemetry events waiting for their samples to be on disk: a streamed
  // sample is a recorded one even if the process dies the next moment.
  std::deque<TelemetryBatch> unstored;
};

// Runs the loop of a started motion until the axis reports its end.
MotionTrace StreamMotion(ServiceContext& context, const ExecutionRequest& request,
                         PreparedMotion& motion,
                         const std::shared_ptr<RecordWriter::Recording>& recording, EventSink& sink,
                         const std::atomic<int>& stop_cause, bool stream_alive);

// Streams the waiting telemetry events whose samples are stored (dropping
// them, counted, while the client is behind).
void StreamStored(const RecordWriter::Recording& recording, EventSink& sink, MotionTrace& trace);

// Why it ended: the loop's own reason first; then the axis's fault or
// e-stop; then all cycles done; then an operator's Stop or the shutdown;
// else an error.
StopOutcome EndOfMotion(const std::optional<StopOutcome>& loop_stop,
                        const hal::AxisStatus& final_status, int requested_cycles,
                        bool operator_stopped, bool shutting_down);

// Fills the measured fields of `summary` from the trace and its outcome
// (all but record_error, telemetry_samples and telemetry_not_streamed,
// which RunExecution sets around the record's close).
void FinishSummary(const MotionTrace& trace, const StopOutcome& outcome, ExecutionSummary& summary);

}  // namespace shuttle::server
