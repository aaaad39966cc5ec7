// The motion runner: lease, record, start, stream, stop, summarise.
#include "execution.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "conversion.h"
#include "cycle_tracker.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::server {
namespace {

constexpr absl::Duration kBatchPeriod = absl::Milliseconds(20);
constexpr size_t kMaxBatchSamples = 2000;

v1::TelemetrySample ToWire(const hal::AxisSample& s) {
  v1::TelemetrySample w;
  w.set_time_s(s.time_s);
  w.set_position_m(s.position_m);
  w.set_velocity_m_s(s.velocity_m_s);
  w.set_torque_n_m(s.torque_n_m);
  w.set_commanded_position_m(s.commanded_position_m);
  w.set_alerts(s.alerts);
  return w;
}

const char* RunStateOf(const std::string& stop_reason) {
  if (stop_reason == "completed") return "completed";
  if (stop_reason == "cancelled" || stop_reason == "deadline" || stop_reason == "shutdown") {
    return "cancelled";
  }
  return "failed";
}

// Replays a recorded run for a repeated idempotency key.
absl::StatusOr<v1::ExecuteSummary> Replay(ServiceContext& context, const std::string& run_id,
                                          EventSink& sink) {
  SHUTTLE_ASSIGN_OR_RETURN(const v1::Run run, context.runs->GetRun(run_id, false));
  v1::ExecuteEvent accepted;
  accepted.mutable_accepted()->set_run_id(run_id);
  accepted.mutable_accepted()->set_axis(run.axis());
  accepted.mutable_accepted()->set_predicted_cycle_hz(run.summary().predicted_cycle_hz());
  accepted.mutable_accepted()->set_replayed(true);
  sink.Send(accepted);
  if (run.state() == "running") {
    return absl::AlreadyExistsError(
        absl::StrCat("idempotency_key: run ", run_id, " with this key is still running"));
  }
  v1::ExecuteSummary summary = run.summary();
  summary.set_run_id(run_id);
  v1::ExecuteEvent done;
  *done.mutable_summary() = summary;
  sink.Send(done);
  return summary;
}

}  // namespace

absl::StatusOr<v1::ExecuteSummary> RunExecution(ServiceContext& context,
                                                const ExecutionRequest& request, EventSink& sink,
                                                const std::atomic<int>& stop_cause) {
  if (!request.idempotency_key.empty()) {
    if (auto run_id = context.runs->RunForKey(request.idempotency_key); run_id.has_value()) {
      return Replay(context, *run_id, sink);
    }
  }
  if (request.cycles < 1 || request.cycles > 1000000) {
    return absl::InvalidArgumentError(
        absl::StrCat("cycles = ", request.cycles, ": must be in [1, 1000000]"));
  }
  if (!(std::isfinite(request.telemetry_hz) && request.telemetry_hz >= 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("telemetry_hz = ", request.telemetry_hz, ": must be finite and >= 0"));
  }
  if (context.shutting_down.load()) return absl::UnavailableError("the server is shutting down");
  SHUTTLE_ASSIGN_OR_RETURN(AxisLease lease, context.axes.Acquire(request.axis));
  hal::Axis& axis = *lease->axis;
  const planner::StageModel& stage = lease->stage;

  // Bad settings are refused here, before a record or any motion.
  SHUTTLE_RETURN_IF_ERROR(planner::VendorSettings(request.settings).Validate(stage.motor));
  const hal::VendorMove move{request.settings.distance_counts, request.settings.vel_limit_rpm,
                             request.settings.acc_limit_rpm_s, request.settings.dwell_ms,
                             request.cycles};
  SHUTTLE_RETURN_IF_ERROR(hal::ValidateVendorMove(axis.Describe(), move));
  SHUTTLE_ASSIGN_OR_RETURN(const planner::VendorPrediction prediction,
                           planner::PredictVendorCycle(request.model.value_or(stage), {},
                                                       request.settings));

  hal::AxisStatus status = axis.ReadStatus();
  if (status.state == hal::AxisState::kDisabled) {
    SHUTTLE_RETURN_IF_ERROR(axis.Enable());
    status = axis.ReadStatus();
  }
  if (status.state != hal::AxisState::kReady) {
    return absl::FailedPreconditionError(absl::StrCat(
        "axis '", lease->name, "' is ", hal::AxisStateName(status.state),
        status.fault.empty() ? "" : absl::StrCat(" (", status.fault, ")"),
        ": clear it (Stop with clear) before moving"));
  }

  const std::string run_id = NewRunId();
  absl::Status created =
      context.runs->CreateRun(run_id, lease->name, request.request_json, request.idempotency_key);
  if (absl::IsAlreadyExists(created)) {  // a concurrent retry with the same key won the race
    if (auto other = context.runs->RunForKey(request.idempotency_key)) {
      return Replay(context, *other, sink);
    }
  }
  SHUTTLE_RETURN_IF_ERROR(created);

  v1::ExecuteSummary summary;
  summary.set_run_id(run_id);
  summary.set_axis(lease->name);
  summary.set_predicted_cycle_hz(prediction.predicted_cycle_hz);
  summary.set_requested_cycles(request.cycles);

  if (absl::Status started = axis.StartMove(move); !started.ok()) {
    summary.set_stop_reason("error");
    summary.set_detail(std::string(started.message()));
    summary.set_axis_state(hal::AxisStateName(axis.ReadStatus().state));
    context.runs->FinishRun(run_id, "failed", summary).IgnoreError();
    return started;
  }

  v1::ExecuteEvent accepted;
  accepted.mutable_accepted()->set_run_id(run_id);
  accepted.mutable_accepted()->set_axis(lease->name);
  accepted.mutable_accepted()->set_predicted_cycle_hz(prediction.predicted_cycle_hz);
  *accepted.mutable_accepted()->mutable_vendor_settings() = server::ToWire(request.settings);
  bool stream_alive = sink.Send(accepted);

  const double stroke_m = planner::CountsToStroke(stage, request.settings.distance_counts);
  CycleTracker cycles(stroke_m);
  const double axis_hz = lease->default_telemetry_hz > 0 ? lease->default_telemetry_hz : 1000.0;
  const int decimate = request.telemetry_hz > 0.0
                           ? std::max(1, static_cast<int>(std::lround(axis_hz / request.telemetry_hz)))
                           : 1;
  std::vector<hal::AxisSample> samples;
  std::vector<v1::TelemetrySample> batch;
  int64_t sample_index = 0;  // samples kept (streamed and recorded)
  int64_t seen = 0;          // samples read from the axis
  double max_error_m = 0.0, peak_torque = 0.0;
  bool stop_requested = false;
  std::string stop_reason;

  while (true) {
    const int cause = stop_cause.load();
    if (!stop_requested && (cause != 0 || !stream_alive || context.shutting_down.load())) {
      axis.Stop(hal::StopKind::kRamp).IgnoreError();
      stop_requested = true;
      stop_reason = cause == static_cast<int>(StopCause::kDeadline) ? "deadline"
                    : cause == static_cast<int>(StopCause::kShutdown) || context.shutting_down.load()
                        ? "shutdown"
                        : "cancelled";
    }
    // One batch per ~20 ms of wall time (or 2000 samples): few, full
    // messages and transactions rather than one per sample.
    samples.clear();
    const absl::Time batch_end = absl::Now() + kBatchPeriod;
    while (samples.size() < kMaxBatchSamples) {
      const absl::Duration left = batch_end - absl::Now();
      if (left <= absl::ZeroDuration()) break;
      const size_t got = axis.ReadTelemetry(samples, kMaxBatchSamples - samples.size(), left);
      if (got == 0 && axis.ReadStatus().state != hal::AxisState::kMoving) break;
    }
    batch.clear();
    for (const hal::AxisSample& s : samples) {
      max_error_m = std::max(max_error_m, std::fabs(s.commanded_position_m - s.position_m));
      peak_torque = std::max(peak_torque, std::fabs(s.torque_n_m));
      if (seen++ % decimate != 0) continue;
      batch.push_back(ToWire(s));
      if (auto period = cycles.Add(s); period.has_value() && stream_alive) {
        v1::ExecuteEvent e;
        e.mutable_cycle()->set_cycle(cycles.cycles());
        e.mutable_cycle()->set_period_s(*period);
        stream_alive = sink.Send(e);
      }
    }
    if (!batch.empty()) {
      // Durable before it is streamed: an acknowledged batch is on disk.
      context.runs->AppendTelemetry(run_id, sample_index, batch).IgnoreError();
      if (request.stream_telemetry && stream_alive) {
        v1::ExecuteEvent e;
        e.mutable_telemetry()->set_first_index(static_cast<uint64_t>(sample_index));
        for (v1::TelemetrySample& t : batch) *e.mutable_telemetry()->add_samples() = std::move(t);
        stream_alive = sink.Send(std::move(e));
      }
      sample_index += static_cast<int64_t>(batch.size());
    }
    status = axis.ReadStatus();
    if (status.state != hal::AxisState::kMoving && samples.empty()) break;
  }

  if (stop_reason.empty()) {
    switch (status.state) {
      case hal::AxisState::kFaulted: stop_reason = "fault"; break;
      case hal::AxisState::kEStopped: stop_reason = "estop"; break;
      default:
        stop_reason = status.completed_cycles >= request.cycles ? "completed" : "error";
    }
  }
  summary.set_measured_cycle_hz(cycles.MeanRateHz());
  if (summary.predicted_cycle_hz() > 0 && summary.measured_cycle_hz() > 0) {
    summary.set_rate_error((summary.measured_cycle_hz() - summary.predicted_cycle_hz()) /
                           summary.predicted_cycle_hz());
  }
  summary.set_completed_cycles(status.completed_cycles);
  summary.set_stop_reason(stop_reason);
  summary.set_detail(status.fault);
  summary.set_max_following_error_m(max_error_m);
  summary.set_peak_torque_n_m(peak_torque);
  summary.set_telemetry_samples(sample_index);
  summary.set_telemetry_dropped(status.telemetry_dropped);
  summary.set_axis_state(hal::AxisStateName(status.state));
  context.runs->FinishRun(run_id, RunStateOf(stop_reason), summary).IgnoreError();
  if (stream_alive) {
    v1::ExecuteEvent e;
    *e.mutable_summary() = summary;
    sink.Send(e);
  }
  return summary;
}

absl::Status StatusOfSummary(const v1::ExecuteSummary& summary) {
  const std::string& reason = summary.stop_reason();
  if (reason == "completed") return absl::OkStatus();
  if (reason == "cancelled") return absl::CancelledError("the client cancelled; the axis ramped to a stop");
  if (reason == "deadline") return absl::DeadlineExceededError("deadline passed; the axis ramped to a stop");
  if (reason == "shutdown") return absl::UnavailableError("the server is shutting down; motion stopped");
  if (reason == "estop") return absl::FailedPreconditionError(absl::StrCat("e-stop: ", summary.detail()));
  if (reason == "fault") {
    if (summary.detail().find("link") != std::string::npos) {
      return absl::UnavailableError(absl::StrCat("axis fault: ", summary.detail()));
    }
    return absl::FailedPreconditionError(absl::StrCat("axis fault: ", summary.detail()));
  }
  return absl::InternalError(absl::StrCat("motion ended early: ", summary.detail()));
}

absl::StatusOr<MotionSpec> MotionFor(ServiceContext& context, const v1::ExecuteRequest& request) {
  switch (request.motion_case()) {
    case v1::ExecuteRequest::kVendorSettings:
      return MotionSpec{FromWire(request.vendor_settings()), std::nullopt};
    case v1::ExecuteRequest::kPlan: {
      const v1::PlanRequest& plan = request.plan();
      if (plan.goal_case() == v1::PlanRequest::kFixedRate ||
          plan.goal_case() == v1::PlanRequest::GOAL_NOT_SET) {
        return absl::InvalidArgumentError(
            "plan.goal: Execute runs vendor moves; give max_rate, stroke_for_rate or predict");
      }
      SHUTTLE_ASSIGN_OR_RETURN(AxisEntry * axis, context.axes.Find(request.axis()));
      // Over the axis's own stage (its configured load included).
      absl::StatusOr<planner::StageModel> stage =
          ResolveStageOver(plan.stage(), context.catalog, axis->stage);
      if (!stage.ok()) {
        return absl::Status(stage.status().code(), absl::StrCat("plan.", stage.status().message()));
      }
      v1::PlanRequest lean = plan;
      lean.set_omit_trajectory(true);
      absl::StatusOr<v1::PlanResponse> response = RunPlan(*stage, lean, PlanDetail::kPaperOnly);
      if (!response.ok()) {
        return absl::Status(response.status().code(),
                            absl::StrCat("plan.", response.status().message()));
      }
      return MotionSpec{FromWire(response->vendor_settings()), *std::move(stage)};
    }
    case v1::ExecuteRequest::MOTION_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("motion: not set; give vendor_settings or plan");
}

}  // namespace shuttle::server
