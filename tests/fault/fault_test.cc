// Faults with real processes: a client cancelled or killed mid-Execute,
// shuttled stopped with SIGTERM or killed with SIGKILL mid-Execute, backend
// faults injected by config. Real-time virtual clock, so stop times are real.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <vector>
#include <cstdio>
#include <fstream>
#include <thread>

#include "gtest/gtest.h"
#include "server_process.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::testing {
namespace {

using Clock = std::chrono::steady_clock;

// Stated bounds, checked here and reported in the closing note.
constexpr double kCancelStopBoundS = 0.10;  // cancel -> last motion sample, axis time
constexpr double kKilledClientStopBoundS = 5.0;  // client SIGKILL -> axis stopped, wall time

v1::Run GetRun(v1::Motion::Stub& stub, const std::string& run_id, bool telemetry) {
  v1::GetRunRequest request;
  request.set_run_id(run_id);
  request.set_include_telemetry(telemetry);
  v1::Run run;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  EXPECT_TRUE(stub.GetRun(&ctx, request, &run).ok());
  return run;
}

// Waits (bounded) for a run to leave "running"; returns it.
v1::Run WaitFinished(v1::Motion::Stub& stub, const std::string& run_id) {
  v1::Run run;
  for (int i = 0; i < 500; ++i) {
    run = GetRun(stub, run_id, false);
    if (run.state() != v1::RUN_STATE_RUNNING) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return run;
}

TEST(Fault, CancelledExecuteRampsToAStopWithinTheBound) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  auto reader = stub->Execute(&ctx, ReferenceSettingsMove(1000));
  v1::ExecuteEvent e;
  std::string run_id;
  double last_seen_s = 0.0;
  const auto start = Clock::now();
  while (reader->Read(&e)) {
    if (e.has_accepted()) run_id = e.accepted().run_id();
    if (e.has_telemetry() && e.telemetry().samples_size() > 0) {
      last_seen_s = e.telemetry().samples(e.telemetry().samples_size() - 1).time_s();
    }
    if (Clock::now() - start > std::chrono::milliseconds(700)) break;
  }
  ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::CANCELLED);
  const v1::Run run = WaitFinished(*stub, run_id);
  EXPECT_EQ(run.state(), v1::RUN_STATE_CANCELLED);
  EXPECT_EQ(run.summary().stop_reason(), v1::STOP_REASON_CANCELLED);
  const v1::Run full = GetRun(*stub, run_id, true);
  ASSERT_GT(full.telemetry_size(), 0);
  // The last sample in which the axis still moves, after the cancel.
  double last_moving_s = last_seen_s;
  for (const v1::TelemetrySample& s : full.telemetry()) {
    if (std::fabs(s.velocity_m_s()) > 1e-3) last_moving_s = std::max(last_moving_s, s.time_s());
  }
  const double stop_s = last_moving_s - last_seen_s;
  std::printf("cancel -> stopped: %.1f ms of axis time (bound %.0f ms)\n", stop_s * 1e3,
              kCancelStopBoundS * 1e3);
  EXPECT_LE(stop_s, kCancelStopBoundS);
  EXPECT_EQ(AxisState(*stub), v1::AXIS_STATE_READY) << AxisFault(*stub);
}

TEST(Fault, PassedDeadlineRampsToAStopAndIsRecorded) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  // Long enough for the run to be accepted on a loaded machine (a passed
  // deadline before that refuses it instead), far shorter than its 1000 cycles.
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(2000));
  auto reader = stub->Execute(&ctx, ReferenceSettingsMove(1000));
  v1::ExecuteEvent e;
  std::string run_id;
  while (reader->Read(&e)) {
    if (e.has_accepted()) run_id = e.accepted().run_id();
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::DEADLINE_EXCEEDED);
  ASSERT_FALSE(run_id.empty());
  const v1::Run run = WaitFinished(*stub, run_id);
  EXPECT_EQ(run.state(), v1::RUN_STATE_DEADLINE);  // recorded as what it was (issue 14, item 5)
  EXPECT_EQ(run.summary().stop_reason(), v1::STOP_REASON_DEADLINE);
  EXPECT_GT(run.telemetry_samples(), 0);
  EXPECT_EQ(AxisState(*stub), v1::AXIS_STATE_READY);
}

TEST(Fault, OfConcurrentExecutesExactlyOneMoves) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  constexpr int kCallers = 6;
  std::vector<grpc::StatusCode> codes(kCallers);
  std::vector<int> accepted(kCallers, 0);
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  for (int i = 0; i < kCallers; ++i) contexts.push_back(std::make_unique<grpc::ClientContext>());
  std::vector<std::thread> threads;
  for (int i = 0; i < kCallers; ++i) {
    threads.emplace_back([&, i] {
      auto stub = server.Stub();
      auto reader = stub->Execute(contexts[i].get(), ReferenceSettingsMove(3));
      v1::ExecuteEvent e;
      while (reader->Read(&e)) accepted[i] += e.has_accepted();
      codes[i] = reader->Finish().error_code();
    });
  }
  for (auto& t : threads) t.join();
  int ok = 0, aborted = 0, moved = 0;
  for (int i = 0; i < kCallers; ++i) {
    ok += codes[i] == grpc::OK;
    aborted += codes[i] == grpc::ABORTED;
    moved += accepted[i];
  }
  EXPECT_EQ(ok, 1);
  EXPECT_EQ(aborted, kCallers - 1);
  EXPECT_EQ(moved, 1) << "only the owner was accepted";
}

TEST(Fault, PlansAndSweepsNeverBlockAnExecutesTelemetry) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  std::atomic<bool> done{false};
  std::atomic<long> plans{0};
  std::vector<std::thread> load;
  for (int i = 0; i < 4; ++i) {
    load.emplace_back([&] {
      auto stub = server.Stub();
      while (!done.load()) {
        grpc::ClientContext ctx;
        v1::SweepRequest sweep;
        sweep.mutable_stroke_range()->set_start(0.01);
        sweep.mutable_stroke_range()->set_stop(0.1);
        sweep.mutable_stroke_range()->set_step(0.001);
        auto reader = stub->Sweep(&ctx, sweep);
        v1::SweepEvent e;
        while (reader->Read(&e)) {
        }
        reader->Finish();
        v1::PlanRequest plan;
        plan.mutable_max_rate()->set_stroke_m(0.04);
        v1::PlanResponse response;
        grpc::ClientContext pctx;
        if (stub->Plan(&pctx, plan, &response).ok()) ++plans;
      }
    });
  }
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  auto reader = stub->Execute(&ctx, ReferenceSettingsMove(4));
  v1::ExecuteEvent e;
  int64_t streamed = 0, gaps = 0;
  v1::ExecuteSummary summary;
  while (reader->Read(&e)) {
    if (e.has_telemetry()) {
      gaps += static_cast<int64_t>(e.telemetry().first_index()) != streamed;
      streamed = static_cast<int64_t>(e.telemetry().first_index()) + e.telemetry().samples_size();
    }
    if (e.has_summary()) summary = e.summary();
  }
  done.store(true);
  for (auto& t : load) t.join();
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_GT(plans.load(), 0);
  EXPECT_EQ(gaps, 0);
  EXPECT_EQ(summary.telemetry_dropped(), 0);
  EXPECT_EQ(streamed, summary.telemetry_samples());
  EXPECT_EQ(summary.completed_cycles(), 4);
  std::printf("%ld plans beside the Execute; %lld samples, none lost\n", plans.load(),
              static_cast<long long>(streamed));
}

TEST(Fault, KilledClientStopsTheAxis) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t client = fork();
  if (client == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    execl(EXECUTE_CLIENT_PATH, EXECUTE_CLIENT_PATH, server.target().c_str(), "1000", nullptr);
    _exit(127);
  }
  close(out[1]);
  FILE* stream = fdopen(out[0], "r");
  char line[256] = {0};
  ASSERT_NE(std::fgets(line, sizeof line, stream), nullptr);
  std::string run_id(line);
  ASSERT_EQ(run_id.rfind("accepted ", 0), 0u) << line;
  run_id = run_id.substr(9, run_id.find('\n') - 9);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(AxisState(*stub), v1::AXIS_STATE_MOVING);
  kill(client, SIGKILL);  // no cancel is ever sent
  waitpid(client, nullptr, 0);
  const auto killed = Clock::now();
  while (AxisState(*stub) == v1::AXIS_STATE_MOVING &&
         Clock::now() - killed <
             std::chrono::seconds(static_cast<int>(kKilledClientStopBoundS) + 5)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double stop_s = std::chrono::duration<double>(Clock::now() - killed).count();
  std::printf("client killed -> axis stopped: %.0f ms (bound %.0f s)\n", stop_s * 1e3,
              kKilledClientStopBoundS);
  EXPECT_LE(stop_s, kKilledClientStopBoundS);
  EXPECT_EQ(AxisState(*stub), v1::AXIS_STATE_READY);
  EXPECT_EQ(WaitFinished(*stub, run_id).state(), v1::RUN_STATE_CANCELLED);
  std::fclose(stream);
}

TEST(Fault, SigtermStopsMotionClosesRecordsAndExitsZero) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  auto reader = stub->Execute(&ctx, ReferenceSettingsMove(1000));
  v1::ExecuteEvent e;
  std::string run_id;
  int batches = 0;
  while (reader->Read(&e)) {
    if (e.has_accepted()) run_id = e.accepted().run_id();
    if (e.has_telemetry() && ++batches == 10) server.Signal(SIGTERM);
  }
  const grpc::Status status = reader->Finish();
  EXPECT_EQ(status.error_code(), grpc::UNAVAILABLE) << status.error_message();
  EXPECT_EQ(server.Wait(), 0);
  // Reopen the same records: the run was closed before exit.
  ServerProcess again({"--clock", "realtime"}, server.run_db());
  ASSERT_TRUE(again.started());
  const v1::Run run = GetRun(*again.Stub(), run_id, false);
  EXPECT_EQ(run.state(), v1::RUN_STATE_CANCELLED);
  EXPECT_EQ(run.summary().stop_reason(), v1::STOP_REASON_SHUTDOWN);
}

TEST(Fault, SigkillLeavesAnInterruptedRunWithItsTelemetry) {
  ServerProcess server({"--clock", "realtime"});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  auto reader = stub->Execute(&ctx, ReferenceSettingsMove(1000));
  v1::ExecuteEvent e;
  std::string run_id;
  int64_t acknowledged = 0;  // samples received: each was written before it was sent
  int batches = 0;
  while (reader->Read(&e)) {
    if (e.has_accepted()) run_id = e.accepted().run_id();
    if (e.has_telemetry()) {
      acknowledged = static_cast<int64_t>(e.telemetry().first_index()) + e.telemetry().samples_size();
      if (++batches == 10) {
        server.Signal(SIGKILL);
        break;
      }
    }
  }
  server.Wait();
  ServerProcess again({"--clock", "realtime"}, server.run_db());
  ASSERT_TRUE(again.started());
  const v1::Run run = GetRun(*again.Stub(), run_id, true);
  EXPECT_EQ(run.state(), v1::RUN_STATE_INTERRUPTED);
  EXPECT_GE(run.telemetry_size(), acknowledged);
  std::printf("SIGKILL: %d samples on disk, %lld acknowledged to the client\n",
              run.telemetry_size(), static_cast<long long>(acknowledged));
  for (int i = 0; i < run.telemetry_size(); ++i) ASSERT_TRUE(std::isfinite(run.telemetry(i).time_s()));
  // The file is sound: ask sqlite3 itself.
  const std::string command = "sqlite3 '" + server.run_db() + "' 'PRAGMA integrity_check'";
  FILE* p = popen(command.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char result[64] = {0};
  ASSERT_NE(std::fgets(result, sizeof result, p), nullptr);
  pclose(p);
  EXPECT_EQ(std::string(result), "ok\n");
}

// An injected backend fault ends the Execute with a clear status; the axis
// refuses motion until cleared.
void ExpectFaultThenRefusal(const std::string& faults_yaml, grpc::StatusCode end_code,
                            v1::AxisState state) {
  const std::string config = WriteTempConfig(
      "axes:\n  - name: axis0\n    backend: virtual\n    virtual:\n      clock: accelerated\n"
      "      faults: {" + faults_yaml + "}\n");
  ServerProcess server({"--config", config});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  grpc::Status status;
  {
    grpc::ClientContext ctx;
    auto reader = stub->Execute(&ctx, ReferenceSettingsMove(50));
    v1::ExecuteEvent e;
    v1::ExecuteSummary summary;
    while (reader->Read(&e)) {
      if (e.has_summary()) summary = e.summary();
    }
    status = reader->Finish();
    EXPECT_EQ(status.error_code(), end_code) << status.error_message();
    EXPECT_LT(summary.completed_cycles(), 50);
  }
  EXPECT_EQ(AxisState(*stub), state);
  {
    grpc::ClientContext ctx;
    auto reader = stub->Execute(&ctx, ReferenceSettingsMove(1));
    v1::ExecuteEvent e;
    while (reader->Read(&e)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::FAILED_PRECONDITION);
  }
}

TEST(Fault, LostLinkEndsTheExecuteAndFaultsTheAxis) {
  ExpectFaultThenRefusal("lost_link_after_s: 1.0", grpc::UNAVAILABLE, v1::AXIS_STATE_FAULTED);
}

TEST(Fault, EStopInputLatches) {
  ExpectFaultThenRefusal("e_stop_after_s: 1.0", grpc::FAILED_PRECONDITION, v1::AXIS_STATE_ESTOPPED);
}

TEST(Fault, TrackingShutdownFaultsTheAxis) {
  ExpectFaultThenRefusal("tracking_shutdown_after_s: 1.0", grpc::FAILED_PRECONDITION,
                         v1::AXIS_STATE_FAULTED);
}

}  // namespace
}  // namespace shuttle::testing
