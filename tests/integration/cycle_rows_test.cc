// A run's cycle rows (issue 24, item 5) over real gRPC and through the CLI:
// one row a cycle, in the record, paged by ListCycles, and the run's
// progress made of them.
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "gtest/gtest.h"
#include "server_process.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::testing {
namespace {

std::string Config() {
  return WriteTempConfig(
      "axes:\n  - name: axis0\n    backend: virtual\n    virtual:\n      clock: accelerated\n");
}

TEST(CycleRows, TheCliRunsAMotionAndListsOneRowACycleFromTheRecord) {
  ServerProcess server({"--config", Config()});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  int code = -1;
  const std::string executed = RunCommand(
      cli + " execute --counts 19200 --vel-limit 3000rpm --acc-limit 299880rpm/s --dwell 1ms "
            "--cycles 25 --json 2>&1",
      &code);
  ASSERT_EQ(code, 0) << executed;
  const std::string run_id = JsonValue(executed, "run_id");
  ASSERT_EQ(run_id.size(), 32u) << executed;
  const std::string rate = JsonValue(executed, "measured_cycle_hz");
  ASSERT_FALSE(rate.empty()) << executed;
  const double measured_hz = std::stod(rate);
  ASSERT_GT(measured_hz, 5.0) << executed;  // 1.5 cm: about 5.6 Hz

  const std::string csv = RunCommand(cli + " runs cycles " + run_id + " --csv 2>&1", &code);
  ASSERT_EQ(code, 0) << csv;
  std::vector<std::string> lines = absl::StrSplit(csv, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 26u) << csv;  // the header and 25 rows
  EXPECT_EQ(lines[0].rfind("cycle,start_time_s,period_s,", 0), 0u) << lines[0];
  double period_sum_s = 0.0;
  for (int k = 1; k <= 25; ++k) {
    const std::vector<std::string> cells = absl::StrSplit(lines[k], ',');
    ASSERT_GE(cells.size(), 10u) << lines[k];
    EXPECT_EQ(cells[0], std::to_string(k));
    // Closed by the next crossing, at the rate the summary measured (its
    // mean); the last by the motion's end.
    const double period_s = std::stod(cells[2]);
    if (k < 25) {
      period_sum_s += period_s;
      EXPECT_NEAR(period_s, 1 / measured_hz, 0.01 / measured_hz) << lines[k];
    } else {
      EXPECT_EQ(period_s, 0.0) << lines[k];
    }
    EXPECT_NEAR(std::stod(cells[4]) - std::stod(cells[3]), 0.015, 0.0005) << lines[k];  // 1.5 cm
  }
  EXPECT_NEAR(24 / period_sum_s, measured_hz, 1e-3 * measured_hz);
  const std::string from = RunCommand(cli + " runs cycles " + run_id + " --from-cycle 20 --csv", &code);
  EXPECT_EQ(code, 0) << from;
  lines = absl::StrSplit(from, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 7u) << from;
  EXPECT_EQ(lines[1].substr(0, 3), "20,");

  const std::string got = RunCommand(cli + " runs get " + run_id + " --json 2>&1", &code);
  ASSERT_EQ(code, 0) << got;
  EXPECT_NE(got.find("\"completed_cycles\": \"25\""), std::string::npos) << got;
  EXPECT_NE(got.find("\"recent_cycle_hz\""), std::string::npos) << got;
  EXPECT_NE(got.find("\"last_cycle\""), std::string::npos) << got;
}

TEST(CycleRows, ListCyclesPagesTheRowsAndRefusesBadPagesAndUnknownRuns) {
  ServerProcess server({"--config", Config()});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  v1::ExecuteRequest r;
  r.mutable_vendor_settings()->set_distance_counts(19200);
  r.mutable_vendor_settings()->set_vel_limit_rpm(3000);
  r.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
  r.mutable_vendor_settings()->set_dwell_ms(1);
  r.set_cycles(12);
  v1::ExecuteSummary summary;
  ASSERT_TRUE(ExecuteToEnd(*stub, r, 60, &summary).ok());
  ASSERT_EQ(summary.completed_cycles(), 12);

  std::vector<int> seen;
  v1::ListCyclesRequest q;
  q.set_run_id(summary.run_id());
  q.set_page_size(5);
  for (int pages = 0; pages < 10; ++pages) {
    grpc::ClientContext ctx;
    v1::ListCyclesResponse page;
    ASSERT_TRUE(stub->ListCycles(&ctx, q, &page).ok());
    for (const v1::CycleCompleted& c : page.cycles()) seen.push_back(c.cycle());
    if (page.next_cycle() == 0) break;
    q.set_start_cycle(page.next_cycle());
  }
  ASSERT_EQ(seen.size(), 12u);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(seen[k], k + 1);

  const auto status_of = [&](const v1::ListCyclesRequest& bad) {
    grpc::ClientContext ctx;
    v1::ListCyclesResponse out;
    return stub->ListCycles(&ctx, bad, &out);
  };
  v1::ListCyclesRequest bad = q;
  bad.set_page_size(40001);
  grpc::Status s = status_of(bad);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("page_size"), std::string::npos) << s.error_message();
  bad = q;
  bad.set_start_cycle(-1);
  s = status_of(bad);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("start_cycle"), std::string::npos) << s.error_message();
  bad = q;
  bad.set_run_id("no-such-run");
  s = status_of(bad);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(s.error_message().find("no-such-run"), std::string::npos) << s.error_message();
}

}  // namespace
}  // namespace shuttle::testing
