// Issue 29, item 1: a Stop that nothing delays, and that applies to every
// motion accepted before its answer. Each attack runs against a real
// shuttled and prints its figure beside the bound it checks.
#include <signal.h>
#include <unistd.h>

#include <cstdlib>

#include <atomic>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include "attack_support.h"
#include "gtest/gtest.h"

namespace shuttle::testing {
namespace {

// Seconds from now until DescribeStage says the axis is no longer moving.
double SecondsUntilAtRest(v1::Motion::Stub& stub, const std::string& token, double give_up_s) {
  const auto start = Clock::now();
  while (SecondsSince(start) < give_up_s) {
    v1::DescribeStageRequest request;
    v1::StageDescription d;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    Authorize(ctx, token);
    if (stub.DescribeStage(&ctx, request, &d).ok() && d.axis_state() != v1::AXIS_STATE_MOVING) {
      return SecondsSince(start);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return give_up_s;
}

struct StopFigure {
  double answered_s = 0.0;
  double at_rest_s = 0.0;  // after the answer
  grpc::Status status;
  int junk_calls = 0;
  v1::StopReason ended = v1::STOP_REASON_UNSPECIFIED;
};

// An Execute moves; an attacker process (tests/fault/junk_client.cc) sends
// junk Plans without pause from `callers` connections (TLS with `ca_file`);
// then an operator's Stop.
StopFigure StopUnderJunk(int callers, const std::shared_ptr<grpc::Channel>& channel,
                         const std::string& target, const std::string& operate_token,
                         const std::string& ca_file) {
  auto stub = v1::Motion::NewStub(channel);
  BackgroundExecute execute(*stub, ReferenceSettingsMove(1000), operate_token);
  StopFigure figure;
  if (!execute.WaitAccepted(10.0)) {
    ADD_FAILURE() << "the Execute was not accepted";
    return figure;
  }
  std::vector<std::string> argv = {JUNK_CLIENT_PATH, target, std::to_string(callers)};
  if (!ca_file.empty()) argv.push_back(ca_file);
  Spawned attacker(argv);
  EXPECT_EQ(attacker.ReadLine(), "started " + std::to_string(callers));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  figure.answered_s = TimedStop(*stub, &figure.status, "", operate_token);
  figure.at_rest_s = SecondsUntilAtRest(*stub, operate_token, 30.0);
  attacker.Signal(SIGTERM);
  const std::string calls = attacker.ReadLine();
  attacker.Wait();
  figure.junk_calls = calls.rfind("calls ", 0) == 0 ? std::atoi(calls.c_str() + 6) : -1;
  figure.ended = execute.Join().summary.stop_reason();
  return figure;
}

// Prints `what`'s figure and checks it: the Stop answered OK within its
// bound, the axis at rest within its own, the run ended STOPPED.
void ReportAndCheck(const char* what, int callers, const StopFigure& f) {
  std::printf("%s from %2d callers: Stop answered in %6.1f ms (bound %.0f), axis at rest %6.1f "
              "ms later (bound %.0f); %d junk calls\n",
              what, callers, f.answered_s * 1e3, kStopAnswerBoundS * 1e3, f.at_rest_s * 1e3,
              kAtRestBoundS * 1e3, f.junk_calls);
  EXPECT_TRUE(f.status.ok()) << f.status.error_message();
  EXPECT_LT(f.answered_s, kStopAnswerBoundS) << callers << " callers";
  EXPECT_LT(f.at_rest_s, kAtRestBoundS) << callers << " callers";
  EXPECT_EQ(f.ended, v1::STOP_REASON_STOPPED);
}

// Junk requests (valid protobuf, 2 MB each) from 2 to 16 callers: the Stop
// is answered and obeyed within its bounds.
TEST(StopPath, JunkRequestsHoldUpNoStop) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  for (int callers : {2, 4, 8, 16}) {
    ReportAndCheck("junk Plans (1,000,000 empty curve points, 2 MB)", callers,
                   StopUnderJunk(callers, server.Channel(), server.target(), "", ""));
  }
}

// The same over TLS, the junk sent with no token (every one UNAUTHENTICATED).
TEST(StopPath, UnauthenticatedJunkOverTlsHoldsUpNoStop) {
  std::string why;
  if (!TlsServer::Possible(&why)) GTEST_SKIP() << why;
  const TlsServer tls("axes:\n  - {name: axis0, virtual: {clock: realtime}}\n");
  ServerProcess server({"--config", tls.config_path});
  ASSERT_TRUE(server.started());
  for (int callers : {4, 8, 16}) {
    ReportAndCheck("TLS, junk Plans with no token", callers,
                   StopUnderJunk(callers, tls.Channel(server), server.target(),
                                 TlsServer::kOperateToken, tls.ca_file));
  }
}

// 300 rounds of an Execute and a Stop 0-3 ms after it. Once the server
// holds the Execute (its initial metadata has come), the Stop applies to
// it: it is refused at its start with nothing moved, or stopped while it
// moves; it never completes (a run of 1,000 cycles outlasts the Stop's
// way). Half the Executes carry a plan (the server plans before it moves),
// half vendor settings. Sent without waiting for the server, the Stop may
// leave before the Execute does (the Execute starts on another thread):
// then it stops nothing, and those rounds are only counted.
TEST(StopPath, AStopAnsweredBeforeTheMotionStartsIsObeyed) {
  std::mt19937 rng(29);
  std::uniform_int_distribution<int> delay_us(0, 3000);
  v1::ExecuteRequest planned;
  planned.mutable_plan()->mutable_max_rate()->set_stroke_m(0.01);
  planned.set_cycles(1000);
  for (const bool wait_held : {false, true}) {
    int completed = 0, unmoved = 0, stopped_moving = 0;
    std::unique_ptr<ServerProcess> server;
    std::unique_ptr<v1::Motion::Stub> stub;
    for (int round = 0; round < 300; ++round) {
      // A fresh stage every 25 rounds: a motion stopped on its way out
      // leaves the carriage there, the next starts from it, and the
      // virtual stage has no homing (1 cm strokes: 25 of them fit the travel).
      if (round % 25 == 0) {
        stub.reset();
        server = std::make_unique<ServerProcess>(std::vector<std::string>{"--clock", "accelerated"});
        ASSERT_TRUE(server->started());
        stub = server->Stub();
      }
      BackgroundExecute execute(*stub, round % 2 == 0 ? ReferenceSettingsMove(1000, 12800) : planned,
                                "", 60);
      if (wait_held) {
        ASSERT_TRUE(execute.WaitHeld(10.0));
      }
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
      grpc::Status stop_status;
      TimedStop(*stub, &stop_status);
      const ExecuteOutcome& out = execute.Join();
      ASSERT_TRUE(stop_status.ok()) << stop_status.error_message();
      if (out.status.ok()) {
        ++completed;
        if (wait_held) ADD_FAILURE() << "round " << round << ": the run completed after a Stop";
      } else if (out.status.error_message().find("nothing moved") != std::string::npos) {
        // Refused at its start: it says so, and nothing of it moved.
        ++unmoved;
        EXPECT_EQ(out.summary.completed_cycles(), 0) << "round " << round;
        EXPECT_EQ(out.telemetry_samples, 0) << "round " << round;
      } else if (out.summary.stop_reason() == v1::STOP_REASON_STOPPED) {
        ++stopped_moving;
      } else if (wait_held) {
        ADD_FAILURE() << "round " << round << ": " << out.status.error_code() << " "
                      << out.status.error_message();
      }
    }
    std::printf("%s: of 300 rounds, %d refused at their start with nothing moved, %d stopped "
                "while they moved, %d completed\n",
                wait_held ? "Stop 0-3 ms after the server holds the Execute"
                          : "Stop 0-3 ms after starting the Execute's thread, not waiting",
                unmoved, stopped_moving, completed);
    if (wait_held) {
      EXPECT_EQ(completed, 0);
      EXPECT_EQ(unmoved + stopped_moving, 300);
      EXPECT_GT(unmoved, 0) << "no round tested a Stop before the motion began";
    }
  }
}

// Two axes; an Execute on axis0; the run database's disk frozen; two
// observe callers of DescribeStage(axis1) and a Plan: the Stop of axis0 is
// answered at once, the Plan too. Then, with a record queue of 100,000
// batches, a motion that nobody stops stops by itself within the bound,
// and its summary's count is its record's.
TEST(StopPath, AFrozenDiskHoldsUpNeitherStopNorPlansNorLetsMotionRunUnrecorded) {
  std::string why;
  if (!FreezableDisk::Possible(&why)) GTEST_SKIP() << why;
  FreezableDisk disk;
  ASSERT_TRUE(disk.ok());
  const std::string config = WriteTempConfig(
      "limits: {record_queue_batches: 100000}\n"
      "axes:\n  - {name: axis0, virtual: {clock: realtime}}\n"
      "  - {name: axis1, virtual: {clock: realtime}}\n");
  auto server = std::make_unique<ServerProcess>(
      std::vector<std::string>{"--config", config}, disk.dir() + "/runs.db",
      std::vector<std::string>{}, ::testing::TempDir() + "frozen-" + std::to_string(getpid()) + ".log");
  ASSERT_TRUE(server->started());
  auto stub = server->Stub();

  double stop_s = -1.0, plan_s = -1.0;
  grpc::Status stop_status, plan_status;
  {
    BackgroundExecute execute(*stub, ReferenceSettingsMove(1000));
    ASSERT_TRUE(execute.WaitAccepted(10.0));
    // The observers' first DescribeStage(axis1) comes during the freeze
    // (nothing of axis1 is cached yet).
    disk.Freeze();
    std::atomic<bool> done{false};
    std::atomic<int> described{0};
    std::vector<std::thread> observers;
    for (int i = 0; i < 2; ++i) {
      observers.emplace_back([&] {
        auto own = server->Stub();
        while (!done.load()) {
          v1::DescribeStageRequest r;
          r.set_axis("axis1");
          v1::StageDescription d;
          grpc::ClientContext ctx;
          ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(35));
          if (own->DescribeStage(&ctx, r, &d).ok()) ++described;
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    stop_s = TimedStop(*stub, &stop_status, "axis0", "", 35.0);
    {
      v1::PlanRequest plan;
      plan.mutable_max_rate()->set_stroke_m(0.04);
      v1::PlanResponse response;
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
      const auto start = Clock::now();
      plan_status = stub->Plan(&ctx, plan, &response);
      plan_s = SecondsSince(start);
    }
    done.store(true);
    disk.Thaw();
    for (std::thread& t : observers) t.join();
    execute.Join();
    std::printf("frozen disk, 2 DescribeStage(axis1) callers (%d answered): Stop(axis0) answered "
                "in %.1f ms (bound %.0f), %s; a Plan answered in %.1f ms, %s\n",
                described.load(), stop_s * 1e3, kStopAnswerBoundS * 1e3,
                stop_status.ok() ? "OK" : stop_status.error_message().c_str(), plan_s * 1e3,
                plan_status.ok() ? "OK" : plan_status.error_message().c_str());
  }
  EXPECT_TRUE(stop_status.ok()) << stop_status.error_message();
  EXPECT_LT(stop_s, kStopAnswerBoundS);
  EXPECT_TRUE(plan_status.ok()) << plan_status.error_message();
  EXPECT_LT(plan_s, 1.0);
  SecondsUntilAtRest(*stub, "", 10.0);

  // Unstopped, the motion ends by itself once its record falls behind.
  BackgroundExecute execute(*stub, ReferenceSettingsMove(1000));
  ASSERT_TRUE(execute.WaitAccepted(10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  disk.Freeze();
  const auto frozen_at = Clock::now();
  double moved_s = -1.0;
  while (SecondsSince(frozen_at) < 40.0) {
    if (AxisState(*stub) != v1::AXIS_STATE_MOVING) {
      moved_s = SecondsSince(frozen_at);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The summary comes once the record's close has waited its time.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  disk.Thaw();
  const ExecuteOutcome& outcome = execute.Join();
  std::printf("frozen disk, record_queue_batches 100000: the unstopped axis moved %.2f s into the "
              "freeze (bound %.1f s): %s\n",
              moved_s, kStorageStopBoundS, outcome.summary.detail().c_str());
  EXPECT_GE(moved_s, 0.0) << "the axis kept moving through the freeze";
  EXPECT_LT(moved_s, kStorageStopBoundS);
  EXPECT_EQ(outcome.summary.stop_reason(), v1::STOP_REASON_STORAGE);
  // The summary's count is the record's, once the record has closed.
  v1::Run run;
  for (int i = 0; i < 200; ++i) {
    v1::GetRunRequest get;
    get.set_run_id(outcome.run_id);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    ASSERT_TRUE(stub->GetRun(&ctx, get, &run).ok());
    if (run.state() != v1::RUN_STATE_RUNNING) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::printf("after the freeze: the summary says %lld samples, the record holds %lld (state %d)\n",
              static_cast<long long>(outcome.summary.telemetry_samples()),
              static_cast<long long>(run.telemetry_samples()), run.state());
  EXPECT_EQ(run.telemetry_samples(), outcome.summary.telemetry_samples());
  EXPECT_EQ(run.summary().telemetry_samples(), outcome.summary.telemetry_samples());
  server.reset();  // thawed first: a process blocked on a frozen disk cannot die
}

}  // namespace
}  // namespace shuttle::testing
