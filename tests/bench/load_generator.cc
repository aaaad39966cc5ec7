// A load generator for shuttled: N concurrent callers of an RPC for a
// bounded time, while one Execute streams telemetry. Reports throughput,
// p50/p99 latency and errors for Plan (max rate, 4 cm) and, in the same
// process against the same server, for a trivial RPC (DescribeStage) as the
// baseline; and the telemetry samples the Execute lost (must be 0).
//
//   shuttle-load --target 127.0.0.1:50051 --callers 8 --seconds 5
//
// Loopback only: it refuses a target that is not 127.0.0.0/8 or localhost.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "CLI/CLI.hpp"
#include "grpcpp/grpcpp.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Result {
  double calls_per_s = 0.0;
  double p50_us = 0.0, p99_us = 0.0;
  long errors = 0;
  long calls = 0;
};

// Runs `callers` threads calling `call` until `seconds` pass.
template <typename Call>
Result Hammer(int callers, double seconds, Call call) {
  std::vector<std::vector<double>> latencies(callers);
  std::vector<long> errors(callers, 0);
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  std::vector<std::thread> threads;
  for (int i = 0; i < callers; ++i) {
    threads.emplace_back([&, i] {
      while (Clock::now() < end) {
        const auto t0 = Clock::now();
        const bool ok = call();
        latencies[i].push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (!ok) ++errors[i];
      }
    });
  }
  for (auto& t : threads) t.join();
  std::vector<double> all;
  Result r;
  for (int i = 0; i < callers; ++i) {
    all.insert(all.end(), latencies[i].begin(), latencies[i].end());
    r.errors += errors[i];
  }
  std::sort(all.begin(), all.end());
  r.calls = static_cast<long>(all.size());
  r.calls_per_s = all.size() / seconds;
  if (!all.empty()) {
    r.p50_us = all[all.size() / 2];
    r.p99_us = all[std::min(all.size() - 1, all.size() * 99 / 100)];
  }
  return r;
}

void Print(const char* name, const Result& r) {
  std::printf("%-14s %9.0f calls/s  p50 %8.1f us  p99 %8.1f us  errors %ld of %ld\n", name,
              r.calls_per_s, r.p50_us, r.p99_us, r.errors, r.calls);
}

bool IsLoopback(const std::string& target) {
  return target.rfind("127.", 0) == 0 || target.rfind("localhost:", 0) == 0 ||
         target.rfind("[::1]:", 0) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shuttle-load: concurrent Plan callers against a local shuttled"};
  std::string target = "127.0.0.1:50051";
  int callers = 8;
  double seconds = 5.0;
  app.add_option("--target", target, "a loopback shuttled");
  app.add_option("--callers", callers, "concurrent callers")->check(CLI::Range(1, 256));
  app.add_option("--seconds", seconds, "duration of each phase")->check(CLI::Range(0.1, 120.0));
  CLI11_PARSE(app, argc, argv);
  if (!IsLoopback(target)) {
    std::fprintf(stderr, "refusing %s: the load generator targets loopback addresses only\n",
                 target.c_str());
    return 2;
  }
  auto channel = grpc::CreateChannel(target, grpc::InsecureChannelCredentials());
  auto stub = shuttle::v1::Motion::NewStub(channel);

  // One Execute streams telemetry for the whole run.
  std::atomic<bool> stop{false};
  long streamed = 0, gaps = 0;
  shuttle::v1::ExecuteSummary summary;
  grpc::Status execute_status;
  grpc::ClientContext execute_ctx;
  std::thread execute([&] {
    shuttle::v1::ExecuteRequest request;
    request.mutable_vendor_settings()->set_distance_counts(51200);
    request.mutable_vendor_settings()->set_vel_limit_rpm(3000);
    request.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
    request.mutable_vendor_settings()->set_dwell_ms(1);
    // Long enough to span both phases (the 4 cm move runs ~2.8 cycles/s),
    // and finite, so its summary arrives.
    request.set_cycles(static_cast<int>(3.0 * (2.0 * seconds + 1.0)) + 1);
    auto reader = stub->Execute(&execute_ctx, request);
    shuttle::v1::ExecuteEvent e;
    while (reader->Read(&e)) {
      if (e.has_telemetry()) {
        if (static_cast<long>(e.telemetry().first_index()) != streamed) ++gaps;
        streamed = static_cast<long>(e.telemetry().first_index()) + e.telemetry().samples_size();
      }
      if (e.has_summary()) summary = e.summary();
    }
    execute_status = reader->Finish();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  shuttle::v1::PlanRequest plan;
  plan.mutable_max_rate()->set_stroke_m(0.04);
  const Result plans = Hammer(callers, seconds, [&] {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    shuttle::v1::PlanResponse response;
    return stub->Plan(&ctx, plan, &response).ok();
  });
  const Result trivial = Hammer(callers, seconds, [&] {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    shuttle::v1::StageDescription response;
    return stub->DescribeStage(&ctx, shuttle::v1::DescribeStageRequest(), &response).ok();
  });
  execute.join();  // the motion ends by itself; its summary counts the samples

  if (!execute_status.ok()) {
    std::fprintf(stderr, "Execute failed: %s\n", execute_status.error_message().c_str());
  }
  std::printf("%d callers, %.1f s per phase, one Execute streaming telemetry throughout\n",
              callers, seconds);
  Print("Plan", plans);
  Print("DescribeStage", trivial);
  std::printf("throughput ratio Plan / DescribeStage: %.3f\n",
              trivial.calls_per_s > 0 ? plans.calls_per_s / trivial.calls_per_s : 0.0);
  const long lost = summary.telemetry_samples() - streamed + summary.telemetry_dropped() + gaps;
  std::printf("telemetry: %ld samples streamed, %lld recorded, %lld dropped by the axis, %ld gaps: "
              "lost %ld\n",
              streamed, static_cast<long long>(summary.telemetry_samples()),
              static_cast<long long>(summary.telemetry_dropped()), gaps, lost);
  return plans.errors == 0 && trivial.errors == 0 && lost == 0 && execute_status.ok() ? 0 : 1;
}
