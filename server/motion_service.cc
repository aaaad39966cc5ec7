// RPC handlers: validation and conversion at the edge, then the planner, the
// axes and the run records.
#include "motion_service.h"

#include "absl/strings/str_cat.h"
#include "calibrate.h"
#include "conversion.h"
#include "execution.h"
#include "google/protobuf/util/json_util.h"
#include "grpc_status.h"
#include "identify.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/envelope.h"
#include "streaming_reactor.h"
#include "sweep.h"

namespace shuttle::server {
namespace {

grpc::ServerUnaryReactor* Done(grpc::CallbackServerContext* call, const absl::Status& status) {
  grpc::ServerUnaryReactor* reactor = call->DefaultReactor();
  reactor->Finish(ToGrpcStatus(status));
  return reactor;
}

std::string ToJson(const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  return json;
}

// Forwards motion events to an Execute stream without ever blocking the
// motion: telemetry waits within the stream's byte budget or is left out;
// the few events that must arrive may take four budgets, and a client that
// has let that much pile up has stopped reading: the stream counts as gone.
class ExecuteSink final : public EventSink {
 public:
  static constexpr size_t kMustArriveBudgets = 4;
  explicit ExecuteSink(StreamingReactor<v1::ExecuteEvent>& reactor) : reactor_(reactor) {}
  bool Send(ExecutionEvent event) override {
    const SendResult result = reactor_.TrySend(ToWire(event), kMustArriveBudgets);
    if (result == SendResult::kFull) stalled_ = true;
    return result == SendResult::kQueued;
  }
  bool ReaderStalled() const override { return stalled_; }
  bool TrySend(ExecutionEvent event, bool& dropped) override {
    const SendResult result = reactor_.TrySend(ToWire(event));
    dropped = result == SendResult::kFull;
    return result != SendResult::kBroken;
  }

 private:
  StreamingReactor<v1::ExecuteEvent>& reactor_;
  bool stalled_ = false;
};

}  // namespace

grpc::ServerUnaryReactor* MotionService::Offload(grpc::CallbackServerContext* call, Role role,
                                                 std::function<absl::Status()> work) {
  if (absl::Status auth = context_.authorizer.Check(*call, role); !auth.ok()) return Done(call, auth);
  grpc::ServerUnaryReactor* reactor = call->DefaultReactor();
  const bool queued = context_.requests->TrySubmit([this, call, reactor, work = std::move(work)] {
    // Work whose caller has gone or whose deadline has passed is not begun.
    if (call->IsCancelled()) {
      reactor->Finish(grpc::Status(grpc::CANCELLED, "the call was cancelled before it ran"));
      return;
    }
    if (call->deadline() <= std::chrono::system_clock::now()) {
      reactor->Finish(grpc::Status(grpc::DEADLINE_EXCEEDED,
                                   "the call's deadline passed while it waited for a request thread"));
      return;
    }
    if (context_.shutting_down.load()) {
      reactor->Finish(grpc::Status(grpc::UNAVAILABLE, "the server is shutting down"));
      return;
    }
    absl::Status status = work();
    if (absl::IsCancelled(status) && call->deadline() <= std::chrono::system_clock::now()) {
      status = absl::DeadlineExceededError(status.message());  // the work stopped at the deadline
    }
    reactor->Finish(ToGrpcStatus(status));
  });
  if (!queued) {
    reactor->Finish(grpc::Status(
        grpc::RESOURCE_EXHAUSTED,
        absl::StrCat("the server is busy: ", context_.requests->max_queued(),
                     " requests already wait for its ", context_.requests->threads(),
                     " request threads (limits.max_queued_requests); retry later")));
  }
  return reactor;
}

bool MotionService::Cancelled(const grpc::CallbackServerContext* call) const {
  return context_.shutting_down.load() || call->IsCancelled() ||
         call->deadline() <= std::chrono::system_clock::now();
}

grpc::ServerUnaryReactor* MotionService::Plan(grpc::CallbackServerContext* call,
                                              const v1::PlanRequest* request,
                                              v1::PlanResponse* response) {
  return Offload(call, Role::kObserve, [this, request, response]() -> absl::Status {
    absl::StatusOr<planner::StageModel> stage =
        ResolveStage(request->stage(), context_.catalog, DefaultStageName(context_));
    if (!stage.ok()) return stage.status();
    absl::StatusOr<v1::PlanResponse> result = RunPlan(*stage, *request);
    if (!result.ok()) return result.status();
    *response = *std::move(result);
    return absl::OkStatus();
  });
}

grpc::ServerWriteReactor<v1::ExecuteEvent>* MotionService::Execute(
    grpc::CallbackServerContext* call, const v1::ExecuteRequest* request) {
  ServiceContext& context = context_;
  const v1::ExecuteRequest copy = *request;
  if (absl::Status auth = context_.authorizer.Check(*call, Role::kOperate); !auth.ok()) {
    return StreamingReactor<v1::ExecuteEvent>::Refused(call, ToGrpcStatus(auth));
  }
  // Execute's worker keeps the process's priority: it runs a motion's loop.
  StreamOptions options;
  options.max_queued_bytes = context_.stream_buffer_bytes;
  return StreamingReactor<v1::ExecuteEvent>::Start(
      call, *context_.streams, options,
      [&context, copy](StreamingReactor<v1::ExecuteEvent>& reactor) {
        absl::StatusOr<MotionSpec> motion = MotionFor(context, copy);
        if (!motion.ok()) return ToGrpcStatus(motion.status());
        ExecutionRequest run;
        run.axis = copy.axis();
        run.settings = motion->settings;
        run.model = std::move(motion->model);
        run.cycles = copy.cycles();
        run.telemetry_hz = copy.telemetry_hz();
        run.request_json = ToJson(copy);
        run.idempotency_key = copy.idempotency_key();
        run.settings_from =
            copy.has_plan() ? SettingsOrigin::kPlan : SettingsOrigin::kVendorSettings;
        ExecuteSink sink(reactor);
        absl::StatusOr<ExecutionSummary> summary =
            RunExecution(context, run, sink, reactor.stop_cause());
        if (!summary.ok()) {
          return ToGrpcStatus(summary.status());
        }
        return ToGrpcStatus(StatusOfSummary(*summary));
      });
}

grpc::ServerWriteReactor<v1::SweepEvent>* MotionService::Sweep(grpc::CallbackServerContext* call,
                                                               const v1::SweepRequest* request) {
  ServiceContext& context = context_;
  const v1::SweepRequest copy = *request;
  if (absl::Status auth =
          context_.authorizer.Check(*call, request->execute() ? Role::kOperate : Role::kObserve);
      !auth.ok()) {
    return StreamingReactor<v1::SweepEvent>::Refused(call, ToGrpcStatus(auth));
  }
  // A plan-only sweep is request work: it runs at the request pool's lower
  // priority. An executed sweep runs motions, so it keeps the process's.
  StreamOptions options;
  options.max_queued_bytes = context_.stream_buffer_bytes;
  options.request_priority = !request->execute();
  return StreamingReactor<v1::SweepEvent>::Start(
      call, *context_.streams, options,
      [&context, copy](StreamingReactor<v1::SweepEvent>& reactor) {
        return RunSweep(
            context, copy, [&reactor](v1::SweepEvent e) { return reactor.Send(std::move(e)); },
            reactor.stop_cause());
      });
}

grpc::ServerUnaryReactor* MotionService::DescribeStage(grpc::CallbackServerContext* call,
                                                       const v1::DescribeStageRequest* request,
                                                       v1::StageDescription* response) {
  if (absl::Status auth = context_.authorizer.Check(*call, Role::kObserve); !auth.ok()) {
    return Done(call, auth);
  }
  absl::StatusOr<AxisEntry*> entry = context_.axes.Find(request->axis());
  if (!entry.ok()) return Done(call, entry.status());
  const AxisEntry& axis = **entry;
  const hal::AxisDescription d = axis.axis->Describe();
  const hal::AxisStatus status = axis.axis->ReadStatus();
  response->set_axis(axis.name);
  response->set_backend(axis.backend);
  *response->mutable_stage() = ToWire(axis.stage);
  response->set_effective_inertia_kg_m2(axis.stage.EffectiveInertia());
  response->set_coulomb_torque_n_m(axis.stage.CoulombTorque());
  response->set_travel_m(d.travel_m);
  response->set_max_vel_limit_rpm(d.max_vel_limit_rpm);
  response->set_max_acc_limit_rpm_s(d.max_acc_limit_rpm_s);
  response->set_tracking_limit_counts(d.tracking_limit_counts);
  response->set_axis_state(ToWire(status.state));
  response->set_fault(status.fault);
  response->set_busy(axis.owned.load());
  v1::AxisDriveTiming& timing = *response->mutable_drive_timing();
  timing.set_ras_delay_ms(d.drive_timing.ras_delay_ms);
  timing.set_move_done_verify_ms(d.drive_timing.move_done_verify_ms);
  timing.set_in_range_window_counts(d.drive_timing.in_range_window_counts);
  timing.set_source(d.drive_timing.source);
  if (std::optional<v1::Calibration> c = LatestCalibration(context_, axis.name)) {
    *response->mutable_calibration() = *std::move(c);
  }
  for (const std::string& name : context_.axes.Names()) response->add_axes(name);
  for (const std::string& name : context_.catalog.MotorNames()) response->add_motors(name);
  for (const std::string& name : context_.catalog.StageNames()) response->add_stages(name);
  return Done(call, absl::OkStatus());
}

grpc::ServerUnaryReactor* MotionService::Stop(grpc::CallbackServerContext* call,
                                              const v1::StopRequest* request,
                                              v1::StopResponse* response) {
  if (absl::Status auth = context_.authorizer.Check(*call, Role::kOperate); !auth.ok()) {
    return Done(call, auth);
  }
  absl::StatusOr<AxisEntry*> entry = context_.axes.Find(request->axis());
  if (!entry.ok()) return Done(call, entry.status());
  hal::Axis& axis = *(*entry)->axis;
  absl::Status status;
  if (!request->clear()) (*entry)->operator_stops.fetch_add(1);
  if (request->clear()) {
    status = axis.Clear();
  } else {
    const hal::StopKind kind = request->kind() == v1::StopRequest::KIND_ESTOP    ? hal::StopKind::kEStop
                               : request->kind() == v1::StopRequest::KIND_ABRUPT ? hal::StopKind::kAbrupt
                                                                                 : hal::StopKind::kRamp;
    status = axis.Stop(kind);
  }
  response->set_axis_state(ToWire(axis.ReadStatus().state));
  return Done(call, status);
}

grpc::ServerUnaryReactor* MotionService::GetRun(grpc::CallbackServerContext* call,
                                                const v1::GetRunRequest* request,
                                                v1::Run* response) {
  return Offload(call, Role::kObserve, [this, request, response]() -> absl::Status {
    absl::StatusOr<v1::Run> run =
        context_.runs->GetRun(request->run_id(), request->include_telemetry());
    if (!run.ok()) return run.status();
    *response = *std::move(run);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MotionService::ListRuns(grpc::CallbackServerContext* call,
                                                  const v1::ListRunsRequest* request,
                                                  v1::ListRunsResponse* response) {
  return Offload(call, Role::kObserve, [this, request, response]() -> absl::Status {
    if (request->limit() < 0 || request->limit() > 1000) {
      return base::InvalidField("limit", request->limit(), "must be in [0, 1000]");
    }
    SHUTTLE_RETURN_IF_ERROR(ValidateRunStateFilter(request->state()));
    absl::StatusOr<std::vector<v1::Run>> runs =
        context_.runs->ListRuns(request->limit() == 0 ? 50 : request->limit(), request->state());
    if (!runs.ok()) return runs.status();
    for (v1::Run& run : *runs) *response->add_runs() = std::move(run);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MotionService::Calibrate(grpc::CallbackServerContext* call,
                                                   const v1::CalibrateRequest* request,
                                                   v1::CalibrateResponse* response) {
  // Saving changes what later motions on the axis predict: operate.
  return Offload(call, request->save() ? Role::kOperate : Role::kObserve,
                 [this, request, response]() -> absl::Status {
                   absl::StatusOr<v1::CalibrateResponse> result = RunCalibrate(context_, *request);
                   if (!result.ok()) return result.status();
                   *response = *std::move(result);
                   return absl::OkStatus();
                 });
}

grpc::ServerUnaryReactor* MotionService::ListCalibrations(
    grpc::CallbackServerContext* call, const v1::ListCalibrationsRequest* request,
    v1::ListCalibrationsResponse* response) {
  return Offload(call, Role::kObserve, [this, request, response]() -> absl::Status {
    absl::StatusOr<v1::ListCalibrationsResponse> result = RunListCalibrations(context_, *request);
    if (!result.ok()) return result.status();
    *response = *std::move(result);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* MotionService::Identify(grpc::CallbackServerContext* call,
                                                  const v1::IdentifyRequest* request,
                                                  v1::IdentifyResponse* response) {
  return Offload(call, Role::kObserve, [this, call, request, response]() -> absl::Status {
    absl::StatusOr<v1::IdentifyResponse> result =
        RunIdentify(context_, *request, [this, call] { return Cancelled(call); });
    if (!result.ok()) return result.status();
    *response = *std::move(result);
    return absl::OkStatus();
  });
}

}  // namespace shuttle::server
