// The call layer: one function per Motion RPC over a StubInterface (a real
// stub or a test double), with the deadline and cancellation of CallOptions.
// Streaming calls hand each message to a callback as it arrives.
#pragma once

#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "cli/cancel.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::cli {

struct CallOptions {
  // Per-call deadline; none: no deadline.
  std::optional<std::chrono::duration<double>> deadline;
  // Cancels the call on Ctrl-C; may be null.
  CancelRegistry* cancel = nullptr;
  // Sent as "authorization: Bearer <token>" when not empty (the server's roles).
  std::string token;
};

// Applies `options` (deadline, token) to `context`.
void ApplyCallOptions(const CallOptions& options, grpc::ClientContext* context);

grpc::Status CallPlan(v1::Motion::StubInterface* stub, const v1::PlanRequest& request,
                      const CallOptions& options, v1::PlanResponse* response);

// Streams ExecuteEvents to `on_event`; returns the stream's final status.
grpc::Status CallExecute(v1::Motion::StubInterface* stub, const v1::ExecuteRequest& request,
                         const CallOptions& options,
                         const std::function<void(const v1::ExecuteEvent&)>& on_event);

// Streams SweepEvents to `on_event`; returns the stream's final status.
grpc::Status CallSweep(v1::Motion::StubInterface* stub, const v1::SweepRequest& request,
                       const CallOptions& options,
                       const std::function<void(const v1::SweepEvent&)>& on_event);

grpc::Status CallDescribeStage(v1::Motion::StubInterface* stub,
                               const v1::DescribeStageRequest& request, const CallOptions& options,
                               v1::StageDescription* response);

grpc::Status CallWatchRun(v1::Motion::StubInterface* stub, const v1::WatchRunRequest& request,
                          const CallOptions& options,
                          const std::function<void(const v1::WatchRunEvent&)>& on_event);
grpc::Status CallStop(v1::Motion::StubInterface* stub, const v1::StopRequest& request,
                      const CallOptions& options, v1::StopResponse* response);

// With include_telemetry, follows the pages to the last (Run.telemetry
// holds every sample from the request's start index).
grpc::Status CallGetRun(v1::Motion::StubInterface* stub, const v1::GetRunRequest& request,
                        const CallOptions& options, v1::Run* response);

grpc::Status CallCalibrate(v1::Motion::StubInterface* stub, const v1::CalibrateRequest& request,
                           const CallOptions& options, v1::CalibrateResponse* response);
grpc::Status CallListCalibrations(v1::Motion::StubInterface* stub,
                                  const v1::ListCalibrationsRequest& request,
                                  const CallOptions& options,
                                  v1::ListCalibrationsResponse* response);
grpc::Status CallIdentify(v1::Motion::StubInterface* stub, const v1::IdentifyRequest& request,
                          const CallOptions& options, v1::IdentifyResponse* response);

// Follows the pages from the request's start_cycle to the last.
grpc::Status CallListCycles(v1::Motion::StubInterface* stub, const v1::ListCyclesRequest& request,
                            const CallOptions& options, v1::ListCyclesResponse* response);

grpc::Status CallListRuns(v1::Motion::StubInterface* stub, const v1::ListRunsRequest& request,
                          const CallOptions& options, v1::ListRunsResponse* response);

}  // namespace shuttle::cli
