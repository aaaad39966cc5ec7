// Issue 29, item 2: no role can exhaust the server. Identify and GetRun
// hold bounded memory, observe-role streams leave slots for motion, files
// are read bounded and regular only (the server's and the CLI's), and
// calibrations stay within what a drive can do. Each test prints its figure.
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

#include "attack_support.h"
#include "gtest/gtest.h"

namespace shuttle::testing {
namespace {

// A finished run of `cycles` reference moves of `counts` on the accelerated
// clock, every sample kept (these are the largest records a run can leave).
std::string RecordRun(v1::Motion::Stub& stub, int cycles, int64_t counts, const std::string& token,
                      int64_t* samples) {
  v1::ExecuteSummary summary;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(600));
  Authorize(ctx, token);
  v1::ExecuteRequest request = ReferenceSettingsMove(cycles, counts);
  request.mutable_record()->set_keep_all_telemetry(true);
  auto reader = stub.Execute(&ctx, request);
  v1::ExecuteEvent e;
  while (reader->Read(&e)) {
    if (e.has_summary()) summary = e.summary();
  }
  const grpc::Status status = reader->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
  *samples = summary.telemetry_samples();
  return summary.run_id();
}

grpc::Status Identify(v1::Motion::Stub& stub, const std::string& run_id, const std::string& token,
                      v1::IdentifyResponse* response) {
  v1::IdentifyRequest request;
  request.set_run_id(run_id);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  Authorize(ctx, token);
  return stub.Identify(&ctx, request, response);
}

// Reads a run's telemetry page by page; the samples read, or -1 on an error.
int64_t ReadAllTelemetry(v1::Motion::Stub& stub, const std::string& run_id,
                         const std::string& token, int* pages, grpc::Status* status) {
  int64_t read = 0;
  v1::GetRunRequest request;
  request.set_run_id(run_id);
  request.set_include_telemetry(true);
  while (true) {
    v1::Run run;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    Authorize(ctx, token);
    *status = stub.GetRun(&ctx, request, &run);
    if (!status->ok()) return -1;
    ++*pages;
    read += run.telemetry_size();
    if (run.telemetry_next_index() <= request.telemetry_start_index() ||
        run.telemetry_next_index() >= run.telemetry_samples()) {
      return read;
    }
    request.set_telemetry_start_index(run.telemetry_next_index());
  }
}

// Two Identify of a run of 1.9 M samples at once (observe role): the
// server's peak memory grows by a bounded amount (they run one at a time,
// and a fit holds its samples, not a rows-by-parameters matrix).
TEST(Exhaustion, TwoIdentifyAtOnceHoldBoundedMemory) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  int64_t samples = 0;
  const std::string run_id = RecordRun(*stub, 5000, 51200, "", &samples);
  ASSERT_GT(samples, 1500000);
  ASSERT_LE(samples, 2000000);
  const long before_kb = PeakResidentKb(server.pid());
  std::vector<grpc::Status> statuses(2);
  std::vector<std::thread> callers;
  const auto start = Clock::now();
  for (int i = 0; i < 2; ++i) {
    callers.emplace_back([&, i] {
      auto own = server.Stub();
      v1::IdentifyResponse response;
      statuses[i] = Identify(*own, run_id, "", &response);
    });
  }
  for (std::thread& t : callers) t.join();
  const double seconds = SecondsSince(start);
  const long after_kb = PeakResidentKb(server.pid());
  std::printf("two Identify at once of %lld samples: both %s and %s in %.1f s; server peak RSS "
              "%ld -> %ld MB (+%ld MB)\n",
              static_cast<long long>(samples), statuses[0].ok() ? "OK" : "failed",
              statuses[1].ok() ? "OK" : "failed", seconds, before_kb / 1024, after_kb / 1024,
              (after_kb - before_kb) / 1024);
  EXPECT_TRUE(statuses[0].ok()) << statuses[0].error_message();
  EXPECT_TRUE(statuses[1].ok()) << statuses[1].error_message();
  EXPECT_LT(after_kb - before_kb, 200 * 1024);
}

// GetRun with the telemetry of a 20,000-cycle run: one page at a time, each
// bounded, and the pages together hold every sample once.
TEST(Exhaustion, GetRunTelemetryComesInBoundedPages) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  int64_t samples = 0;
  const std::string run_id = RecordRun(*stub, 20000, 12800, "", &samples);
  ASSERT_GT(samples, 1000000);
  const long before_kb = PeakResidentKb(server.pid());
  // One call, as a client that does not page makes it.
  v1::GetRunRequest request;
  request.set_run_id(run_id);
  request.set_include_telemetry(true);
  v1::Run first;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  const grpc::Status one = stub->GetRun(&ctx, request, &first);
  const long one_kb = PeakResidentKb(server.pid());
  int pages = 0;
  grpc::Status all_status;
  const auto start = Clock::now();
  const int64_t read = ReadAllTelemetry(*stub, run_id, "", &pages, &all_status);
  const double seconds = SecondsSince(start);
  const long all_kb = PeakResidentKb(server.pid());
  std::printf("GetRun of a 20,000-cycle run (%lld samples): one call %s with %d samples, server "
              "peak RSS +%ld MB; all %d pages (%lld samples) in %.1f s, +%ld MB in all\n",
              static_cast<long long>(samples),
              one.ok() ? "OK" : one.error_message().substr(0, 80).c_str(), first.telemetry_size(),
              (one_kb - before_kb) / 1024, pages, static_cast<long long>(read), seconds,
              (all_kb - before_kb) / 1024);
  ASSERT_TRUE(one.ok()) << one.error_message();
  EXPECT_LE(first.telemetry_size(), 50000);
  EXPECT_EQ(first.telemetry_next_index(), first.telemetry_size());
  ASSERT_TRUE(all_status.ok()) << all_status.error_message();
  EXPECT_EQ(read, samples);
  EXPECT_LT(all_kb - before_kb, 64 * 1024);
}

// Sweeps that are never read, from an observe token, hold their slots: 40
// of them cannot take the slots kept for motion, so an operator's Execute
// still runs.
TEST(Exhaustion, ObserveRoleStreamsCannotDenyAnExecute) {
  std::string why;
  if (!TlsServer::Possible(&why)) GTEST_SKIP() << why;
  const TlsServer tls("axes:\n  - {name: axis0, virtual: {clock: accelerated}}\n");
  ServerProcess server({"--config", tls.config_path});
  ASSERT_TRUE(server.started());
  auto stub = v1::Motion::NewStub(tls.Channel(server));
  v1::SweepRequest big;
  big.mutable_stroke_range()->set_start(0.01);
  big.mutable_stroke_range()->set_stop(0.10);
  big.mutable_stroke_range()->set_step(0.000001);  // 90,001 points: never done unread
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::SweepEvent>>> readers;
  int held = 0, refused = 0;
  for (int i = 0; i < 40; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    Authorize(*contexts.back(), TlsServer::kObserveToken);
    readers.push_back(stub->Sweep(contexts.back().get(), big));
    v1::SweepEvent first;
    if (readers.back()->Read(&first)) {
      ++held;
    } else {
      const grpc::Status s = readers.back()->Finish();
      EXPECT_EQ(s.error_code(), grpc::RESOURCE_EXHAUSTED) << s.error_message();
      ++refused;
      readers.pop_back();  // finished
      contexts.pop_back();
    }
  }
  v1::ExecuteSummary summary;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  Authorize(ctx, TlsServer::kOperateToken);
  auto execute = stub->Execute(&ctx, ReferenceSettingsMove(5));
  v1::ExecuteEvent e;
  while (execute->Read(&e)) {
    if (e.has_summary()) summary = e.summary();
  }
  const grpc::Status status = execute->Finish();
  std::printf("40 unread observe-role Sweeps: %d hold a slot, %d refused; the operator's Execute: "
              "%s\n",
              held, refused, status.ok() ? "completed" : status.error_message().c_str());
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(summary.stop_reason(), v1::STOP_REASON_COMPLETED);
  EXPECT_GT(refused, 0);
  for (auto& c : contexts) c->TryCancel();
  v1::SweepEvent drained;
  for (auto& r : readers) {
    while (r->Read(&drained)) {
    }
    r->Finish();
  }
}

// /dev/zero and a FIFO wherever the server or the CLI reads a file: each
// is refused at once, naming the file, without reading it.
TEST(Exhaustion, FilesAreReadBoundedAndRegularOnly) {
  const std::string dir = ::testing::TempDir() + "shuttle-files-" + std::to_string(getpid());
  Shell("mkdir -p '" + dir + "'");
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // A cgroup keeps a binary that reads /dev/zero whole from taking the machine.
  std::string why;
  std::unique_ptr<MemoryCgroup> cgroup;
  if (MemoryCgroup::Possible(&why)) cgroup = std::make_unique<MemoryCgroup>(512ll << 20);
  const std::vector<std::string> launcher =
      cgroup != nullptr && cgroup->ok() ? cgroup->Launcher() : std::vector<std::string>{};
  if (launcher.empty()) std::printf("(no memory cgroup here: %s)\n", why.c_str());
  const auto config_with = [&](const std::string& name, const std::string& yaml) {
    const std::string path = dir + "/" + name + ".yaml";
    std::ofstream(path) << yaml;
    return path;
  };
  struct Case {
    std::string what;
    std::vector<std::string> args;
  };
  std::vector<Case> cases;
  for (const std::string& file : {std::string("/dev/zero"), fifo}) {
    const std::string tag = file == fifo ? "a FIFO" : "/dev/zero";
    cases.push_back({"--config " + tag, {"--config", file}});
    cases.push_back({"motor_files: [" + tag + "]",
                     {"--config", config_with("motor-" + std::to_string(cases.size()),
                                              "motor_files: [" + file + "]\n")}});
    cases.push_back({"auth token_file " + tag,
                     {"--config", config_with("token-" + std::to_string(cases.size()),
                                              "auth:\n  tokens:\n    - {role: observe, "
                                              "token_file: " + file + "}\n")}});
    cases.push_back({"--token-file operate=" + tag, {"--token-file", "operate=" + file}});
    cases.push_back({"--tls-cert " + tag, {"--tls-cert", file, "--tls-key", file}});
  }
  for (const Case& c : cases) {
    std::vector<std::string> argv = {ShuttledPath(), "--listen", "127.0.0.1:0", "--run-db",
                                     dir + "/runs.db"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const ProgramRun run = RunProgram(argv, 10.0, launcher);
    std::printf("shuttled %-32s: %s after %.2f s%s\n", c.what.c_str(),
                run.timed_out    ? "still running (killed)"
                : run.signal != 0 ? ("killed by signal " + std::to_string(run.signal)).c_str()
                                  : ("exit " + std::to_string(run.exit_code)).c_str(),
                run.seconds,
                run.output.find("not a regular file") != std::string::npos ? ", names the file"
                                                                            : "");
    EXPECT_FALSE(run.timed_out) << c.what;
    EXPECT_EQ(run.signal, 0) << c.what;
    EXPECT_EQ(run.exit_code, 2) << c.what << ": " << run.output.substr(0, 300);
    EXPECT_NE(run.output.find("not a regular file"), std::string::npos)
        << c.what << ": " << run.output.substr(0, 300);
    EXPECT_LT(run.seconds, 5.0) << c.what;
  }
  // The CLI: a fleet file of /dev/zero, a FIFO, and one of 50,000 stages.
  const std::string many = dir + "/fleet-50000.txt";
  {
    std::ofstream out(many);
    for (int i = 0; i < 50000; ++i) out << "127.0.0.1:" << (10000 + i % 50000) << "\n";
  }
  for (const std::string& fleet : {std::string("/dev/zero"), fifo, many}) {
    const ProgramRun run = RunProgram(
        {ShuttlectlPath(), "--fleet", fleet, "--deadline", "2s", "describe"}, 20.0, launcher);
    std::printf("shuttlectl --fleet %-24s: %s after %.2f s: %s\n",
                fleet == many ? "(50,000 stages)" : fleet == fifo ? "(a FIFO)" : fleet.c_str(),
                run.timed_out    ? "still running (killed)"
                : run.signal != 0 ? ("killed by signal " + std::to_string(run.signal)).c_str()
                                  : ("exit " + std::to_string(run.exit_code)).c_str(),
                run.seconds, run.output.substr(0, run.output.find('\n')).c_str());
    EXPECT_FALSE(run.timed_out) << fleet;
    EXPECT_EQ(run.signal, 0) << fleet;
    EXPECT_NE(run.exit_code, 0) << fleet;
    EXPECT_LT(run.seconds, 5.0) << fleet;
  }
}

// 20,000 saves of a calibration keep the newest 100; a rate that would make
// the drive add a minute to every move is refused with the range.
TEST(Exhaustion, CalibrationsStayWithinWhatADriveCanDo) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  v1::CalibrateRequest save;
  save.set_axis("axis0");
  save.set_save(true);
  save.mutable_vendor_settings()->set_distance_counts(38400);
  save.mutable_vendor_settings()->set_vel_limit_rpm(3000);
  save.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
  save.mutable_vendor_settings()->set_dwell_ms(1);
  save.set_measured_cycle_hz(3.05);
  std::atomic<int> saved{0};
  std::vector<std::thread> savers;
  const auto start = Clock::now();
  for (int t = 0; t < 4; ++t) {
    savers.emplace_back([&] {
      auto own = server.Stub();
      for (int i = 0; i < 5000; ++i) {
        v1::CalibrateResponse response;
        grpc::ClientContext ctx;
        ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
        if (own->Calibrate(&ctx, save, &response).ok()) ++saved;
      }
    });
  }
  for (std::thread& t : savers) t.join();
  const double seconds = SecondsSince(start);
  auto stub = server.Stub();
  v1::ListCalibrationsRequest list;
  list.set_axis("axis0");
  v1::ListCalibrationsResponse kept;
  grpc::ClientContext ctx;
  ASSERT_TRUE(stub->ListCalibrations(&ctx, list, &kept).ok());
  struct stat st {};
  stat(server.run_db().c_str(), &st);

  v1::CalibrateRequest absurd = save;
  absurd.set_measured_cycle_hz(0.0083);
  v1::CalibrateResponse response;
  grpc::ClientContext ctx2;
  const grpc::Status refused = stub->Calibrate(&ctx2, absurd, &response);
  std::printf("20,000 calibration saves: %d saved in %.1f s, %d kept, run DB %lld kB; a measured "
              "0.0083 Hz: %s\n",
              saved.load(), seconds, kept.calibrations_size(),
              static_cast<long long>(st.st_size / 1024), refused.error_message().c_str());
  EXPECT_EQ(saved.load(), 20000);
  EXPECT_EQ(kept.calibrations_size(), 100);
  EXPECT_EQ(refused.error_code(), grpc::OUT_OF_RANGE);
  EXPECT_EQ(BadRequestField(refused), "measured_cycle_hz");
  EXPECT_NE(refused.error_message().find("a drive adds [0, 1100] ms"), std::string::npos)
      << refused.error_message();
}

// Everything at once under the Kubernetes limit of 512 MiB: two Identify,
// two GetRun of a 20,000-cycle run's telemetry, 40 observe-role Sweeps,
// while an operator's Execute runs: the server lives, the Execute completes.
TEST(Exhaustion, UnderA512MiBLimitEveryRoleAtOnceLeavesTheExecuteRunning) {
  std::string why;
  if (!MemoryCgroup::Possible(&why) || !TlsServer::Possible(&why)) GTEST_SKIP() << why;
  MemoryCgroup cgroup(512ll << 20);
  ASSERT_TRUE(cgroup.ok());
  const TlsServer tls("axes:\n  - {name: axis0, virtual: {clock: accelerated}}\n");
  ServerProcess server({"--config", tls.config_path}, "", cgroup.Launcher());
  ASSERT_TRUE(server.started());
  const std::string operate = TlsServer::kOperateToken, observe = TlsServer::kObserveToken;
  auto stub = v1::Motion::NewStub(tls.Channel(server));
  int64_t identify_samples = 0, long_samples = 0;
  const std::string identify_run = RecordRun(*stub, 5000, 51200, operate, &identify_samples);
  const std::string long_run = RecordRun(*stub, 20000, 12800, operate, &long_samples);

  std::atomic<bool> done{false};
  std::vector<std::thread> load;
  std::vector<grpc::Status> identified(2), paged(2);
  for (int i = 0; i < 2; ++i) {
    load.emplace_back([&, i] {
      auto own = v1::Motion::NewStub(tls.Channel(server));
      v1::IdentifyResponse response;
      identified[i] = Identify(*own, identify_run, observe, &response);
    });
    load.emplace_back([&, i] {
      auto own = v1::Motion::NewStub(tls.Channel(server));
      int pages = 0;
      ReadAllTelemetry(*own, long_run, observe, &pages, &paged[i]);
    });
  }
  std::atomic<int> sweeps_held{0};
  load.emplace_back([&] {
    auto own = v1::Motion::NewStub(tls.Channel(server));
    v1::SweepRequest big;
    big.mutable_stroke_range()->set_start(0.01);
    big.mutable_stroke_range()->set_stop(0.10);
    big.mutable_stroke_range()->set_step(0.000001);
    std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
    std::vector<std::unique_ptr<grpc::ClientReader<v1::SweepEvent>>> readers;
    for (int i = 0; i < 40; ++i) {
      contexts.push_back(std::make_unique<grpc::ClientContext>());
      Authorize(*contexts.back(), observe);
      readers.push_back(own->Sweep(contexts.back().get(), big));
      v1::SweepEvent first;
      if (readers.back()->Read(&first)) {
        ++sweeps_held;
      } else {
        readers.back()->Finish();
        readers.pop_back();  // refused: finished
        contexts.pop_back();
      }
    }
    while (!done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (auto& c : contexts) c->TryCancel();
    v1::SweepEvent e;
    for (auto& r : readers) {
      while (r->Read(&e)) {
      }
      r->Finish();
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  v1::ExecuteSummary summary;
  grpc::Status executed;
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    Authorize(ctx, operate);
    auto reader = stub->Execute(&ctx, ReferenceSettingsMove(200));
    v1::ExecuteEvent e;
    while (reader->Read(&e)) {
      if (e.has_summary()) summary = e.summary();
    }
    executed = reader->Finish();
  }
  done.store(true);
  for (std::thread& t : load) t.join();
  grpc::ClientContext ctx;
  Authorize(ctx, observe);
  v1::StageDescription d;
  const grpc::Status alive = stub->DescribeStage(&ctx, v1::DescribeStageRequest(), &d);
  std::printf("512 MiB: 2 Identify (%s, %s), 2 paged GetRun of %lld samples (%s, %s), %d observe "
              "Sweeps held; the Execute %s; the server %s, its peak RSS %ld MB; cgroup peak %lld "
              "MB (page cache of the run DB included), OOM kills %lld\n",
              identified[0].ok() ? "OK" : identified[0].error_message().c_str(),
              identified[1].ok() ? "OK" : identified[1].error_message().c_str(),
              static_cast<long long>(long_samples), paged[0].ok() ? "OK" : "failed",
              paged[1].ok() ? "OK" : "failed", sweeps_held.load(),
              executed.ok() ? "completed" : executed.error_message().c_str(),
              alive.ok() ? "lives" : "is gone", PeakResidentKb(server.pid()) / 1024,
              cgroup.PeakBytes() >> 20, cgroup.OomKills());
  EXPECT_TRUE(alive.ok()) << alive.error_message();
  EXPECT_TRUE(executed.ok()) << executed.error_message();
  EXPECT_EQ(summary.completed_cycles(), 200);
  EXPECT_EQ(cgroup.OomKills(), 0);
  EXPECT_TRUE(identified[0].ok() && identified[1].ok());
  EXPECT_TRUE(paged[0].ok() && paged[1].ok());
}

}  // namespace
}  // namespace shuttle::testing
