// The call layer and the command runners against an in-process fake Motion
// server over a real socket: replies, error details, streams, cancellation.
#include "cli/calls.h"

#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "cli/verbs/verbs.h"
#include "cli/exit_codes.h"
#include "cli/fanout.h"
#include "cli/rpc_error.h"
#include "fake_motion_server.h"

namespace shuttle::cli {
namespace {

using testing::FakeBehaviour;
using testing::FakeMotionServer;
using ::testing::HasSubstr;

class CallsTest : public ::testing::Test {
 protected:
  void SetUp() override { stub_ = InsecureStubFactory()(server_.target()); }

  FakeMotionServer server_;
  std::unique_ptr<v1::Motion::StubInterface> stub_;
  CallOptions options_{std::chrono::duration<double>(10.0), nullptr};
};

TEST_F(CallsTest, PlanRoundTrip) {
  v1::PlanRequest request;
  request.mutable_max_rate()->set_stroke_m(0.04);
  v1::PlanResponse response;
  const grpc::Status status = CallPlan(stub_.get(), request, options_, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.branch(), v1::BRANCH_MAX_TRAJECTORY);
  EXPECT_DOUBLE_EQ(response.stroke_m(), 0.04);
  EXPECT_DOUBLE_EQ(response.cycle_hz(), testing::FakeMotionService::RateForStroke(0.04));
  EXPECT_DOUBLE_EQ(server_.service().last_plan().max_rate().stroke_m(), 0.04);
}

TEST_F(CallsTest, BadRequestDetailsCrossTheWire) {
  FakeBehaviour behaviour;
  behaviour.fail_code = grpc::StatusCode::OUT_OF_RANGE;
  behaviour.fail_message = "stroke beyond the travel";
  behaviour.fail_field = "max_rate.stroke_m";
  behaviour.fail_description = "0.5 m > travel 0.3 m";
  server_.service().set_behaviour(behaviour);
  v1::PlanRequest request;
  request.mutable_max_rate()->set_stroke_m(0.5);
  v1::PlanResponse response;
  const RpcError error = DecodeRpcError(CallPlan(stub_.get(), request, options_, &response));
  EXPECT_EQ(error.code, grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_EQ(error.message, "stroke beyond the travel");
  ASSERT_EQ(error.violations.size(), 1u);
  EXPECT_EQ(error.violations[0].field, "max_rate.stroke_m");
  EXPECT_EQ(error.violations[0].description, "0.5 m > travel 0.3 m");
}

TEST_F(CallsTest, ExecuteStreamsEveryEventKind) {
  v1::ExecuteRequest request;
  request.set_cycles(3);
  int accepted = 0, cycles = 0, telemetry = 0, summaries = 0;
  const grpc::Status status =
      CallExecute(stub_.get(), request, options_, [&](const v1::ExecuteEvent& event) {
        accepted += event.has_accepted();
        cycles += event.has_cycle();
        telemetry += event.has_telemetry();
        summaries += event.has_summary();
      });
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(accepted, 1);
  EXPECT_EQ(cycles, 3);
  EXPECT_EQ(telemetry, 1);
  EXPECT_EQ(summaries, 1);
}

TEST_F(CallsTest, RunExecuteReportsAnEarlyStop) {
  FakeBehaviour behaviour;
  behaviour.stop_reason = v1::STOP_REASON_FAULT;
  server_.service().set_behaviour(behaviour);
  v1::ExecuteRequest request;
  request.set_cycles(2);
  const TargetResult result =
      RunExecute(stub_.get(), request, options_, TargetOutput{OutputFormat::kJson});
  EXPECT_TRUE(result.status.ok());
  EXPECT_EQ(result.exit_code, kExitRunIncomplete);
  EXPECT_THAT(result.json, HasSubstr("\"stop_reason\": \"STOP_REASON_FAULT\""));
  ASSERT_FALSE(result.notes.empty());
  EXPECT_THAT(result.notes[0], HasSubstr("stopped early: fault"));
}

TEST_F(CallsTest, CtrlCCancelsExecuteAndTheSummaryComesFromGetRun) {
  FakeBehaviour behaviour;
  behaviour.execute_blocks = true;
  server_.service().set_behaviour(behaviour);
  CancelRegistry cancel;
  CallOptions options;
  options.cancel = &cancel;
  v1::ExecuteRequest request;
  request.set_cycles(100);
  std::promise<void> accepted;
  ExecuteOptions execute_options;
  execute_options.summary_wait_s = 5.0;
  execute_options.on_event = [&](const v1::ExecuteEvent& event) {
    if (event.has_accepted()) accepted.set_value();
  };
  std::future<TargetResult> result = std::async(std::launch::async, [&] {
    return RunExecute(stub_.get(), request, options, TargetOutput{OutputFormat::kJson},
                      execute_options);
  });
  ASSERT_EQ(accepted.get_future().wait_for(std::chrono::seconds(10)), std::future_status::ready);
  cancel.CancelAll();  // what the SIGINT thread does
  const TargetResult outcome = result.get();
  EXPECT_EQ(outcome.status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(outcome.exit_code, kExitInterrupted);
  EXPECT_THAT(outcome.json, HasSubstr("\"stop_reason\": \"STOP_REASON_CANCELLED\""));
  ASSERT_FALSE(outcome.notes.empty());
  EXPECT_THAT(outcome.notes[0], HasSubstr("interrupted: run run-1 ended 'cancelled'"));
}

TEST_F(CallsTest, CtrlCBeforeAcceptedSaysSo) {
  FakeBehaviour behaviour;
  behaviour.execute_blocks = true;
  server_.service().set_behaviour(behaviour);
  CancelRegistry cancel;
  cancel.CancelAll();
  CallOptions options;
  options.cancel = &cancel;
  v1::ExecuteRequest request;
  request.set_cycles(1);
  const TargetResult outcome = RunExecute(stub_.get(), request, options, {});
  EXPECT_EQ(outcome.exit_code, kExitInterrupted);
  ASSERT_FALSE(outcome.notes.empty());
  EXPECT_THAT(outcome.notes[0], HasSubstr("before the server accepted the run"));
}

TEST_F(CallsTest, ACallStartedAfterCancelAllIsCancelled) {
  CancelRegistry cancel;
  cancel.CancelAll();
  CallOptions options;
  options.cancel = &cancel;
  v1::StageDescription response;
  const grpc::Status status = CallDescribeStage(stub_.get(), {}, options, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(CallsTest, SweepKeepsIndexOrderAndCountsFailedPoints) {
  FakeBehaviour behaviour;
  behaviour.travel_m = 0.05;
  server_.service().set_behaviour(behaviour);
  v1::SweepRequest request;
  request.add_strokes_m(0.04);
  request.add_strokes_m(0.06);
  request.add_loads_kg(0.0);
  request.add_loads_kg(10.0);
  const TargetResult result = RunSweep(stub_.get(), request, options_, {});
  EXPECT_TRUE(result.status.ok());
  EXPECT_EQ(result.exit_code, kExitPointsFailed);
  ASSERT_EQ(result.table.rows.size(), 4u);
  EXPECT_EQ(result.table.rows[3][result.table.ColumnIndex("index")].Text(), "3");
  EXPECT_THAT(result.notes.back(), HasSubstr("2 of 4 points failed"));
}

TEST_F(CallsTest, DeadlineExceeded) {
  FakeBehaviour behaviour;
  behaviour.execute_blocks = true;
  server_.service().set_behaviour(behaviour);
  CallOptions options;
  options.deadline = std::chrono::duration<double>(0.2);
  v1::ExecuteRequest request;
  request.set_cycles(1);
  const TargetResult result = RunExecute(stub_.get(), request, options, {});
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(result.exit_code, 24);
}

TEST(Calls, UnreachableServerIsUnavailable) {
  std::string target;
  {
    FakeMotionServer server;
    target = server.target();
  }
  std::unique_ptr<v1::Motion::StubInterface> stub = InsecureStubFactory()(target);
  const TargetResult result = RunDescribe(stub.get(), {}, CallOptions{});
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(result.exit_code, 34);
}

}  // namespace
}  // namespace shuttle::cli
