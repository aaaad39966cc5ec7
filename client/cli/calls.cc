// Context setup and stream draining for each Motion RPC.
#include "cli/calls.h"

#include <chrono>
#include <memory>

namespace shuttle::cli {
namespace {

// Runs one unary call with a fresh context.
template <typename Request, typename Response, typename Method>
grpc::Status Unary(const CallOptions& options, const Request& request, Response* response,
                   Method method) {
  grpc::ClientContext context;
  ApplyCallOptions(options, &context);
  CancelRegistry::Scope scope(options.cancel, &context);
  return method(&context, request, response);
}

// Runs one server-streaming call with a fresh context, draining it into `on_message`.
template <typename Message, typename Open>
grpc::Status Stream(const CallOptions& options, Open open,
                    const std::function<void(const Message&)>& on_message) {
  grpc::ClientContext context;
  ApplyCallOptions(options, &context);
  CancelRegistry::Scope scope(options.cancel, &context);
  std::unique_ptr<grpc::ClientReaderInterface<Message>> reader = open(&context);
  Message message;
  while (reader->Read(&message)) {
    if (on_message) on_message(message);
  }
  return reader->Finish();
}

}  // namespace

void ApplyCallOptions(const CallOptions& options, grpc::ClientContext* context) {
  if (options.deadline.has_value() && options.deadline->count() > 0.0) {
    context->set_deadline(
        std::chrono::system_clock::now() +
        std::chrono::duration_cast<std::chrono::system_clock::duration>(*options.deadline));
  }
  if (!options.token.empty()) context->AddMetadata("authorization", "Bearer " + options.token);
}

grpc::Status CallPlan(v1::Motion::StubInterface* stub, const v1::PlanRequest& request,
                      const CallOptions& options, v1::PlanResponse* response) {
  return Unary(options, request, response,
               [stub](grpc::ClientContext* c, const v1::PlanRequest& q, v1::PlanResponse* r) {
                 return stub->Plan(c, q, r);
               });
}

grpc::Status CallExecute(v1::Motion::StubInterface* stub, const v1::ExecuteRequest& request,
                         const CallOptions& options,
                         const std::function<void(const v1::ExecuteEvent&)>& on_event) {
  return Stream<v1::ExecuteEvent>(
      options, [&](grpc::ClientContext* c) { return stub->Execute(c, request); }, on_event);
}

grpc::Status CallWatchRun(v1::Motion::StubInterface* stub, const v1::WatchRunRequest& request,
                          const CallOptions& options,
                          const std::function<void(const v1::WatchRunEvent&)>& on_event) {
  return Stream<v1::WatchRunEvent>(
      options, [&](grpc::ClientContext* c) { return stub->WatchRun(c, request); }, on_event);
}

grpc::Status CallSweep(v1::Motion::StubInterface* stub, const v1::SweepRequest& request,
                       const CallOptions& options,
                       const std::function<void(const v1::SweepEvent&)>& on_event) {
  return Stream<v1::SweepEvent>(
      options, [&](grpc::ClientContext* c) { return stub->Sweep(c, request); }, on_event);
}

grpc::Status CallDescribeStage(v1::Motion::StubInterface* stub,
                               const v1::DescribeStageRequest& request, const CallOptions& options,
                               v1::StageDescription* response) {
  return Unary(options, request, response,
               [stub](grpc::ClientContext* c, const v1::DescribeStageRequest& q,
                      v1::StageDescription* r) { return stub->DescribeStage(c, q, r); });
}

grpc::Status CallStop(v1::Motion::StubInterface* stub, const v1::StopRequest& request,
                      const CallOptions& options, v1::StopResponse* response) {
  return Unary(options, request, response,
               [stub](grpc::ClientContext* c, const v1::StopRequest& q, v1::StopResponse* r) {
                 return stub->Stop(c, q, r);
               });
}

grpc::Status CallGetRun(v1::Motion::StubInterface* stub, const v1::GetRunRequest& request,
                        const CallOptions& options, v1::Run* response) {
  const auto get = [stub](grpc::ClientContext* c, const v1::GetRunRequest& q, v1::Run* r) {
    return stub->GetRun(c, q, r);
  };
  grpc::Status status = Unary(options, request, response, get);
  // The telemetry comes a page at a time: ask for the rest until the last.
  v1::GetRunRequest next = request;
  while (status.ok() && request.include_telemetry() &&
         response->telemetry_next_index() < response->telemetry_samples() &&
         response->telemetry_next_index() > next.telemetry_start_index()) {
    next.set_telemetry_start_index(response->telemetry_next_index());
    v1::Run page;
    status = Unary(options, next, &page, get);
    if (!status.ok()) break;
    for (v1::TelemetrySample& sample : *page.mutable_telemetry()) {
      *response->add_telemetry() = std::move(sample);
    }
    response->set_telemetry_next_index(page.telemetry_next_index());
  }
  return status;
}

grpc::Status CallListCycles(v1::Motion::StubInterface* stub, const v1::ListCyclesRequest& request,
                            const CallOptions& options, v1::ListCyclesResponse* response) {
  const auto list = [stub](grpc::ClientContext* c, const v1::ListCyclesRequest& q,
                           v1::ListCyclesResponse* r) { return stub->ListCycles(c, q, r); };
  grpc::Status status = Unary(options, request, response, list);
  v1::ListCyclesRequest next = request;
  while (status.ok() && response->next_cycle() > next.start_cycle()) {
    next.set_start_cycle(response->next_cycle());
    v1::ListCyclesResponse page;
    status = Unary(options, next, &page, list);
    if (!status.ok()) break;
    for (v1::CycleCompleted& c : *page.mutable_cycles()) *response->add_cycles() = std::move(c);
    response->set_next_cycle(page.next_cycle());
  }
  return status;
}

grpc::Status CallListRuns(v1::Motion::StubInterface* stub, const v1::ListRunsRequest& request,
                          const CallOptions& options, v1::ListRunsResponse* response) {
  return Unary(options, request, response,
               [stub](grpc::ClientContext* c, const v1::ListRunsRequest& q,
                      v1::ListRunsResponse* r) { return stub->ListRuns(c, q, r); });
}

grpc::Status CallCalibrate(v1::Motion::StubInterface* stub, const v1::CalibrateRequest& request,
                           const CallOptions& options, v1::CalibrateResponse* response) {
  return Unary(options, request, response,
               [stub](grpc::ClientContext* c, const v1::CalibrateRequest& q,
                      v1::CalibrateResponse* r) { return stub->Calibrate(c, q, r); });
}

grpc::Status CallListCalibrations(v1::Motion::StubInterface* stub,
                                  const v1::ListCalibrationsRequest& request,
                                  const CallOptions& options,
                                  v1::ListCalibrationsResponse* response) {
  return Unary(options, request, response,
               [stub](grpc::ClientContext* c, const v1::ListCalibrationsRequest& q,
                      v1::ListCalibrationsResponse* r) { return stub->ListCalibrations(c, q, r); });
}

grpc::Status CallIdentify(v1::Motion::StubInterface* stub, const v1::IdentifyRequest& request,
                          const CallOptions& options, v1::IdentifyResponse* response) {
  return Unary(options, request, response,
               [stub](grpc::ClientContext* c, const v1::IdentifyRequest& q,
                      v1::IdentifyResponse* r) { return stub->Identify(c, q, r); });
}

}  // namespace shuttle::cli
