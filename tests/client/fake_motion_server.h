// An in-process shuttle.v1.Motion server on a free 127.0.0.1 port with a
// scripted fake service: the client tests talk real gRPC over a real socket.
#pragma once

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::cli::testing {

// What the fake does; set before the calls (guarded by the service's mutex).
struct FakeBehaviour {
  // Every RPC fails with this code (not OK), message and BadRequest violation.
  grpc::StatusCode fail_code = grpc::StatusCode::OK;
  std::string fail_message = "rejected by the fake";
  std::string fail_field;        // empty: no BadRequest detail
  std::string fail_description;  // of the violation
  // Execute: the summary's stop_reason.
  v1::StopReason stop_reason = v1::STOP_REASON_COMPLETED;
  // Execute: after Accepted, wait until the client cancels, then record the
  // run as cancelled (GetRun gives its summary).
  bool execute_blocks = false;
  // Sweep: a point with a stroke above this [m] carries an error.
  double travel_m = 1.0;
};

class FakeMotionService final : public v1::Motion::Service {
 public:
  grpc::Status Plan(grpc::ServerContext* context, const v1::PlanRequest* request,
                    v1::PlanResponse* response) override;
  grpc::Status Execute(grpc::ServerContext* context, const v1::ExecuteRequest* request,
                       grpc::ServerWriter<v1::ExecuteEvent>* writer) override;
  grpc::Status Sweep(grpc::ServerContext* context, const v1::SweepRequest* request,
                     grpc::ServerWriter<v1::SweepEvent>* writer) override;
  grpc::Status DescribeStage(grpc::ServerContext* context, const v1::DescribeStageRequest* request,
                             v1::StageDescription* response) override;
  grpc::Status Stop(grpc::ServerContext* context, const v1::StopRequest* request,
                    v1::StopResponse* response) override;
  grpc::Status GetRun(grpc::ServerContext* context, const v1::GetRunRequest* request,
                      v1::Run* response) override;
  grpc::Status ListRuns(grpc::ServerContext* context, const v1::ListRunsRequest* request,
                        v1::ListRunsResponse* response) override;
  // A fixed fit for any recorded run; NOT_FOUND for others.
  grpc::Status Identify(grpc::ServerContext* context, const v1::IdentifyRequest* request,
                        v1::IdentifyResponse* response) override;

  void set_behaviour(const FakeBehaviour& behaviour);
  // The number of RPCs received.
  int calls() const { return calls_.load(); }
  // True while an Execute waits for its cancellation (execute_blocks).
  bool execute_waiting() const { return execute_waiting_.load(); }
  v1::PlanRequest last_plan() const;
  v1::ExecuteRequest last_execute() const;
  v1::SweepRequest last_sweep() const;
  v1::StopRequest last_stop() const;
  v1::IdentifyRequest last_identify() const;
  // The "authorization" metadata of the last Plan ("" when none was sent).
  std::string last_authorization() const;

  // The cycle rate the fake plans for a stroke [Hz]: 0.1076 m Hz / stroke.
  static double RateForStroke(double stroke_m) { return 0.1076 / stroke_m; }

 private:
  // Counts the call; returns the scripted failure, or OK.
  grpc::Status Begin();
  FakeBehaviour behaviour() const;

  mutable std::mutex mutex_;
  FakeBehaviour behaviour_;              // guarded by mutex_
  v1::PlanRequest last_plan_;            // guarded by mutex_
  v1::ExecuteRequest last_execute_;      // guarded by mutex_
  v1::SweepRequest last_sweep_;          // guarded by mutex_
  v1::StopRequest last_stop_;            // guarded by mutex_
  v1::IdentifyRequest last_identify_;    // guarded by mutex_
  std::string last_authorization_;       // guarded by mutex_
  std::map<std::string, v1::Run> runs_;  // guarded by mutex_
  int next_run_ = 1;                     // guarded by mutex_
  std::atomic<int> calls_{0};
  std::atomic<bool> execute_waiting_{false};
};

// Starts a FakeMotionService on 127.0.0.1:<free port>; stops it on destruction.
class FakeMotionServer {
 public:
  // `credentials`: null for plaintext.
  explicit FakeMotionServer(std::shared_ptr<grpc::ServerCredentials> credentials = nullptr);
  ~FakeMotionServer();
  FakeMotionServer(const FakeMotionServer&) = delete;
  FakeMotionServer& operator=(const FakeMotionServer&) = delete;

  // "127.0.0.1:<port>".
  const std::string& target() const { return target_; }
  FakeMotionService& service() { return service_; }
  // Stops serving (later calls to target() fail with UNAVAILABLE).
  void Shutdown();

 private:
  FakeMotionService service_;
  std::unique_ptr<grpc::Server> server_;
  std::string target_;
};

}  // namespace shuttle::cli::testing
