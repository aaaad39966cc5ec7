// The shuttle.v1.Motion service on gRPC's callback API.
#pragma once

#include <functional>

#include "absl/status/status.h"
#include "service_context.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::server {

class MotionService final : public v1::Motion::CallbackService {
 public:
  explicit MotionService(ServiceContext& context) : context_(context) {}

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* call, const v1::PlanRequest* request,
                                 v1::PlanResponse* response) override;
  grpc::ServerWriteReactor<v1::ExecuteEvent>* Execute(grpc::CallbackServerContext* call,
                                                      const v1::ExecuteRequest* request) override;
  grpc::ServerWriteReactor<v1::SweepEvent>* Sweep(grpc::CallbackServerContext* call,
                                                  const v1::SweepRequest* request) override;
  grpc::ServerUnaryReactor* DescribeStage(grpc::CallbackServerContext* call,
                                          const v1::DescribeStageRequest* request,
                                          v1::StageDescription* response) override;
  grpc::ServerUnaryReactor* Stop(grpc::CallbackServerContext* call, const v1::StopRequest* request,
                                 v1::StopResponse* response) override;
  grpc::ServerUnaryReactor* GetRun(grpc::CallbackServerContext* call,
                                   const v1::GetRunRequest* request, v1::Run* response) override;
  grpc::ServerUnaryReactor* ListRuns(grpc::CallbackServerContext* call,
                                     const v1::ListRunsRequest* request,
                                     v1::ListRunsResponse* response) override;
  grpc::ServerUnaryReactor* Identify(grpc::CallbackServerContext* call,
                                     const v1::IdentifyRequest* request,
                                     v1::IdentifyResponse* response) override;
  grpc::ServerUnaryReactor* Calibrate(grpc::CallbackServerContext* call,
                                      const v1::CalibrateRequest* request,
                                      v1::CalibrateResponse* response) override;
  grpc::ServerUnaryReactor* ListCalibrations(grpc::CallbackServerContext* call,
                                             const v1::ListCalibrationsRequest* request,
                                             v1::ListCalibrationsResponse* response) override;

 private:
  // Checks `role`, then runs `work` on the request pool and finishes the
  // call with its status: gRPC's thread returns at once. A full queue is
  // RESOURCE_EXHAUSTED.
  grpc::ServerUnaryReactor* Offload(grpc::CallbackServerContext* call, Role role,
                                    std::function<absl::Status()> work);
  // True once the call is cancelled, past its deadline, or the server stops.
  bool Cancelled(const grpc::CallbackServerContext* call) const;

  ServiceContext& context_;
};

}  // namespace shuttle::server
