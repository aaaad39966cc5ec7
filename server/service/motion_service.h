// The shuttle.v1.Motion service on gRPC's callback API, every method raw.
//
// What runs where (the README's "Limits" has the figures):
//   gRPC's threads: the caller's role, the request's size against its
//     method's bound (request_bytes.h), and Stop and DescribeStage whole
//     (tiny requests, memory only). Nothing there parses a large message,
//     touches the disk or waits for other work.
//   the compute pool (ServiceContext::requests): Plan.
//   the records pool (ServiceContext::record_requests): GetRun, ListRuns, ListCycles,
//     Calibrate, ListCalibrations, which read or write SQLite.
//   the Identify pool (one thread): Identify, one fit at a time.
//   a thread per stream (within StreamSlots): Execute, Sweep and WatchRun.
//   a thread per detached run (ServiceContext::detached): its motion.
// A request is parsed where its work runs.
#pragma once

#include <functional>
#include <utility>

#include "absl/status/status.h"
#include "shuttle/server/service/auth.h"
#include "shuttle/server/service/request_bytes.h"
#include "shuttle/server/service_context.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::server {

namespace motion_internal {
using v1::Motion;
// Every method of the service, raw: its handler gets the request's bytes.
using RawMotionService = Motion::WithRawCallbackMethod_Plan<
    Motion::WithRawCallbackMethod_Execute<Motion::WithRawCallbackMethod_Sweep<
        Motion::WithRawCallbackMethod_DescribeStage<Motion::WithRawCallbackMethod_Stop<
            Motion::WithRawCallbackMethod_GetRun<Motion::WithRawCallbackMethod_ListRuns<
                Motion::WithRawCallbackMethod_ListCycles<Motion::WithRawCallbackMethod_Identify<
                    Motion::WithRawCallbackMethod_Calibrate<
                        Motion::WithRawCallbackMethod_ListCalibrations<
                            Motion::WithRawCallbackMethod_WatchRun<Motion::Service>>>>>>>>>>>>;
}  // namespace motion_internal

class MotionService final : public motion_internal::RawMotionService {
 public:
  MotionService(ServiceContext& context, Authorizer authorizer)
      : context_(context), authorizer_(std::move(authorizer)) {}

  using Unary = grpc::ServerUnaryReactor;
  using Bytes = grpc::ByteBuffer;
  using Call = grpc::CallbackServerContext;

  Unary* Plan(Call* call, const Bytes* request, Bytes* response) override;
  grpc::ServerWriteReactor<Bytes>* Execute(Call* call, const Bytes* request) override;
  grpc::ServerWriteReactor<Bytes>* Sweep(Call* call, const Bytes* request) override;
  Unary* DescribeStage(Call* call, const Bytes* request, Bytes* response) override;
  Unary* Stop(Call* call, const Bytes* request, Bytes* response) override;
  Unary* GetRun(Call* call, const Bytes* request, Bytes* response) override;
  Unary* ListRuns(Call* call, const Bytes* request, Bytes* response) override;
  Unary* ListCycles(Call* call, const Bytes* request, Bytes* response) override;
  Unary* Identify(Call* call, const Bytes* request, Bytes* response) override;
  Unary* Calibrate(Call* call, const Bytes* request, Bytes* response) override;
  Unary* ListCalibrations(Call* call, const Bytes* request, Bytes* response) override;
  grpc::ServerWriteReactor<Bytes>* WatchRun(Call* call, const Bytes* request) override;

 private:
  // Where a unary call's work runs.
  enum class Lane { kInline, kCompute, kRecords, kIdentify };

  // Checks `role` and the request's size on gRPC's thread, then, on `lane`,
  // parses the request, runs `work` and finishes the call with its status
  // (and the response, serialized there). A full pool is RESOURCE_EXHAUSTED.
  template <typename Request, typename Response>
  Unary* Serve(Call* call, const Bytes* request, Bytes* response, Role role, Lane lane,
               const RequestBound& bound,
               std::function<absl::Status(const Request&, Response&)> work);
  // True once the call is cancelled, past its deadline, or the server stops.
  bool Cancelled(const Call* call) const;

  absl::Status DescribeStageNow(const v1::DescribeStageRequest& request,
                                v1::StageDescription& response);
  absl::Status StopNow(const v1::StopRequest& request, v1::StopResponse& response);

  ServiceContext& context_;
  const Authorizer authorizer_;  // who may call what
};

}  // namespace shuttle::server
