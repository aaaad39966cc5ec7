// The run store on a real SQLite file: a run from created to finished, the
// idempotency key, the state filter, telemetry in order, and a run left
// running by a process that died read back as interrupted.
#include "shuttle/server/records/run_store.h"
#include "shuttle/server/wire/page_token.h"
#include "shuttle/server/wire/runs_wire.h"

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <sqlite3.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace shuttle::server {
namespace {

using ::testing::HasSubstr;

class RunStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = ::testing::TempDir() + "run_store_test_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db";
    Remove();
    store_ = Open();
  }
  void TearDown() override {
    store_.reset();
    Remove();
  }
  std::unique_ptr<RunStore> Open() {
    absl::StatusOr<std::unique_ptr<RunStore>> store = RunStore::Open(path_);
    EXPECT_TRUE(store.ok()) << store.status();
    return store.ok() ? *std::move(store) : nullptr;
  }
  void Remove() {
    for (const char* suffix : {"", "-wal", "-shm", "-journal", ".lock"}) {
      std::remove((path_ + suffix).c_str());
    }
  }
  std::string path_;
  std::unique_ptr<RunStore> store_;
};

TEST_F(RunStoreTest, ARunGoesFromRunningToItsFinalStateWithItsSummary) {
  ASSERT_TRUE(store_->CreateRun("r1", "axis0", "{\"cycles\":2}", "").ok());
  absl::StatusOr<v1::Run> run = store_->GetRun("r1");
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->state(), v1::RUN_STATE_RUNNING);
  EXPECT_EQ(run->axis(), "axis0");
  EXPECT_EQ(run->request_json(), "{\"cycles\":2}");
  EXPECT_FALSE(run->created_at().empty());

  std::vector<hal::AxisSample> samples(3);
  for (int i = 0; i < 3; ++i) samples[i].time_s = 0.001 * i;
  ASSERT_TRUE(store_->AppendTelemetry("r1", 0, samples).ok());
  v1::ExecuteSummary summary;
  summary.set_stop_reason(v1::STOP_REASON_COMPLETED);
  summary.set_completed_cycles(2);
  ASSERT_TRUE(store_->FinishRun("r1", v1::RUN_STATE_COMPLETED, summary).ok());

  run = store_->GetRun("r1", TelemetryPage{});
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->state(), v1::RUN_STATE_COMPLETED);
  EXPECT_EQ(run->summary().stop_reason(), v1::STOP_REASON_COMPLETED);
  EXPECT_EQ(run->summary().completed_cycles(), 2);
  EXPECT_FALSE(run->finished_at().empty());
  ASSERT_EQ(run->telemetry_size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(run->telemetry(i).time_s(), 0.001 * i);
  EXPECT_TRUE(absl::IsNotFound(store_->GetRun("nope").status()));
}

TEST_F(RunStoreTest, AnIdempotencyKeyNamesOneRun) {
  ASSERT_TRUE(store_->CreateRun("r1", "axis0", "{}", "key-1").ok());
  EXPECT_TRUE(absl::IsAlreadyExists(store_->CreateRun("r2", "axis0", "{}", "key-1")));
  ASSERT_TRUE(store_->RunForKey("key-1").has_value());
  EXPECT_EQ(*store_->RunForKey("key-1"), "r1");
  EXPECT_FALSE(store_->RunForKey("key-2").has_value());
  EXPECT_TRUE(absl::IsNotFound(store_->GetRun("r2").status()));  // nothing written
}

TEST_F(RunStoreTest, ListRunsFiltersByStateNewestFirst) {
  for (const char* id : {"a", "b", "c"}) ASSERT_TRUE(store_->CreateRun(id, "axis0", "{}", "").ok());
  ASSERT_TRUE(store_->FinishRun("a", v1::RUN_STATE_COMPLETED, {}).ok());
  ASSERT_TRUE(store_->FinishRun("b", v1::RUN_STATE_FAILED, {}).ok());
  absl::StatusOr<std::vector<v1::Run>> all = store_->ListRuns(10, v1::RUN_STATE_UNSPECIFIED);
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 3u);
  EXPECT_EQ(all->front().run_id(), "c");
  EXPECT_EQ(all->back().run_id(), "a");
  absl::StatusOr<std::vector<v1::Run>> failed = store_->ListRuns(10, v1::RUN_STATE_FAILED);
  ASSERT_TRUE(failed.ok());
  ASSERT_EQ(failed->size(), 1u);
  EXPECT_EQ(failed->front().run_id(), "b");
  absl::StatusOr<std::vector<v1::Run>> one = store_->ListRuns(1, v1::RUN_STATE_UNSPECIFIED);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
}

// ListRuns paging (issue 26, item 4) through the wire's request and tokens:
// 2,500 runs in pages of 100 give each run exactly once, newest first, while
// a run is recorded between every two pages (none of those appear: they are
// newer than the listing's first page); a token is bound to its filters.
TEST_F(RunStoreTest, PagesOf100Over2500RunsGiveEachOnceWhileRunsAreAdded) {
  constexpr int kRuns = 2500;
  for (int i = 0; i < kRuns; ++i) {
    ASSERT_TRUE(store_->CreateRun(absl::StrFormat("run%04d", i), i % 2 == 0 ? "axis0" : "axis1",
                                  "{}", "")
                    .ok());
  }
  v1::ListRunsRequest request;
  request.set_page_size(100);
  std::set<std::string> seen;
  std::string previous_created_at = "~";
  int pages = 0;
  while (true) {
    absl::StatusOr<ListRunsCall> call = ListRunsCallFromWire(request);
    ASSERT_TRUE(call.ok()) << call.status();
    absl::StatusOr<ListPage<v1::Run>> page = store_->ListRunPage(call->query);
    ASSERT_TRUE(page.ok()) << page.status();
    ++pages;
    for (const v1::Run& run : page->rows) {
      EXPECT_TRUE(seen.insert(run.run_id()).second) << run.run_id() << " listed twice";
      EXPECT_LE(run.created_at(), previous_created_at) << "not newest first";
      previous_created_at = run.created_at();
    }
    ASSERT_TRUE(store_->CreateRun(absl::StrCat("added", pages), "axis0", "{}", "").ok());
    if (!page->next.has_value()) break;
    request.set_page_token(PageToken(*page->next, call->filters));
  }
  EXPECT_EQ(pages, kRuns / 100);
  EXPECT_EQ(seen.size(), static_cast<size_t>(kRuns));
  EXPECT_EQ(seen.count("run0000"), 1u);
  EXPECT_EQ(seen.count("added1"), 0u);

  // The axis filter, in pages of 1000: the 1,250 runs on axis1.
  v1::ListRunsRequest by_axis;
  by_axis.set_axis("axis1");
  by_axis.set_page_size(1000);
  size_t on_axis1 = 0;
  std::string token;
  do {
    by_axis.set_page_token(token);
    absl::StatusOr<ListRunsCall> call = ListRunsCallFromWire(by_axis);
    ASSERT_TRUE(call.ok()) << call.status();
    absl::StatusOr<ListPage<v1::Run>> page = store_->ListRunPage(call->query);
    ASSERT_TRUE(page.ok()) << page.status();
    for (const v1::Run& run : page->rows) {
      EXPECT_EQ(run.axis(), "axis1");
      ++on_axis1;
    }
    token = page->next.has_value() ? PageToken(*page->next, call->filters) : "";
  } while (!token.empty());
  EXPECT_EQ(on_axis1, static_cast<size_t>(kRuns / 2));

  // A token is refused with other filters, and a made-up one.
  v1::ListRunsRequest first;
  first.set_page_size(10);
  absl::StatusOr<ListRunsCall> call = ListRunsCallFromWire(first);
  ASSERT_TRUE(call.ok());
  absl::StatusOr<ListPage<v1::Run>> page = store_->ListRunPage(call->query);
  ASSERT_TRUE(page.ok() && page->next.has_value());
  v1::ListRunsRequest other = first;
  other.set_page_token(PageToken(*page->next, call->filters));
  other.set_axis("axis0");
  absl::StatusOr<ListRunsCall> refused = ListRunsCallFromWire(other);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("page_token"));
  other.set_page_token("not a token");
  EXPECT_EQ(ListRunsCallFromWire(other).status().code(), absl::StatusCode::kInvalidArgument);
  first.set_page_size(1001);
  EXPECT_THAT(ListRunsCallFromWire(first).status().message(), HasSubstr("page_size"));
}

// A summary as versions before the output enums wrote it: stop_reason and
// axis_state were strings (fields 8 and 14). It reads back on the enums.
TEST_F(RunStoreTest, ASummaryOfAnEarlierVersionKeepsHowItsRunEnded) {
  v1::ExecuteSummary now;
  now.set_run_id("old");
  now.set_completed_cycles(3);
  std::string legacy = now.SerializeAsString();
  const auto append_string = [&legacy](int field, const std::string& text) {
    legacy += static_cast<char>((field << 3) | 2);  // length-delimited
    legacy += static_cast<char>(text.size());
    legacy += text;
  };
  append_string(8, "completed");
  append_string(14, "e-stopped");
  v1::ExecuteSummary parsed;
  ASSERT_TRUE(parsed.ParseFromString(legacy));  // the old fields stay unknown fields
  ASSERT_TRUE(store_->CreateRun("old", "axis0", "{}", "").ok());
  ASSERT_TRUE(store_->FinishRun("old", v1::RUN_STATE_COMPLETED, parsed).ok());
  const absl::StatusOr<v1::Run> run = store_->GetRun("old");
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->summary().stop_reason(), v1::STOP_REASON_COMPLETED);
  EXPECT_EQ(run->summary().axis_state(), v1::AXIS_STATE_ESTOPPED);
  EXPECT_EQ(run->summary().completed_cycles(), 3);
}

// One server per database: a second open while the first holds it is
// refused naming the holder, so it cannot take the first's moving runs for
// interrupted ones; once the first has closed (or died), it opens.
TEST_F(RunStoreTest, ASecondOpenWhileTheFirstHoldsItIsRefused) {
  ASSERT_TRUE(store_->CreateRun("moving", "axis0", "{}", "").ok());
  absl::StatusOr<std::unique_ptr<RunStore>> second = RunStore::Open(path_);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(second.status().message()),
              HasSubstr("is in use by another shuttled (pid " + std::to_string(getpid()) + ")"));
  EXPECT_EQ(store_->GetRun("moving")->state(), v1::RUN_STATE_RUNNING);  // untouched
  store_.reset();
  store_ = Open();
  ASSERT_NE(store_, nullptr);
  EXPECT_EQ(store_->GetRun("moving")->state(), v1::RUN_STATE_INTERRUPTED);
}

TEST_F(RunStoreTest, ARunLeftRunningReadsAsInterruptedAfterARestart) {
  ASSERT_TRUE(store_->CreateRun("r1", "axis0", "{}", "").ok());
  ASSERT_TRUE(store_->CreateRun("r2", "axis0", "{}", "").ok());
  ASSERT_TRUE(store_->FinishRun("r2", v1::RUN_STATE_STOPPED, {}).ok());
  store_.reset();  // the process "dies" with r1 running
  store_ = Open();
  ASSERT_NE(store_, nullptr);
  EXPECT_EQ(store_->GetRun("r1")->state(), v1::RUN_STATE_INTERRUPTED);
  EXPECT_EQ(store_->GetRun("r2")->state(), v1::RUN_STATE_STOPPED);
  const absl::StatusOr<std::string> integrity = store_->IntegrityCheck();
  ASSERT_TRUE(integrity.ok());
  EXPECT_EQ(*integrity, "ok");
}

}  // namespace
}  // namespace shuttle::server

namespace shuttle::server {
namespace {

CycleCompleted Row(int cycle, double period_s) {
  CycleCompleted c;
  c.cycle = cycle;
  c.period_s = period_s;
  c.start_time_s = 0.5 * cycle;
  c.max_position_m = 0.04;
  c.peak_torque_n_m = 1.0 + 0.01 * cycle;
  return c;
}

TEST_F(RunStoreTest, CycleRowsMoveTheLiveProgressAndACutRecordKeepsOnlyItsRows) {
  ExecutionSummary accepted;
  accepted.requested_cycles = 10;
  accepted.predicted_cycle_hz = 2.0;
  ASSERT_TRUE(store_->CreateRun("r1", "axis0", "{}", "", accepted).ok());
  ASSERT_TRUE(store_->AppendTelemetry("r1", 0, {}, {Row(1, 0.5), Row(2, 0.5)}).ok());
  ASSERT_TRUE(store_->AppendTelemetry("r1", 0, {}, {Row(3, 0.25)}).ok());
  absl::StatusOr<v1::Run> run = store_->GetRun("r1");
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->state(), v1::RUN_STATE_RUNNING);
  EXPECT_EQ(run->progress().completed_cycles(), 3);
  EXPECT_EQ(run->progress().requested_cycles(), 10);
  EXPECT_DOUBLE_EQ(run->progress().measured_cycle_hz(), 3 / 1.25);
  EXPECT_DOUBLE_EQ(run->progress().recent_cycle_hz(), 3 / 1.25);
  EXPECT_EQ(run->progress().last_cycle().cycle(), 3);
  EXPECT_DOUBLE_EQ(run->progress().last_cycle().peak_torque_n_m(), 1.03);
  EXPECT_NEAR(run->progress().remaining_s(), 7 / 2.4, 1e-9);  // at the recent rate

  // The close cut the record at 2 rows: the third, written after, goes.
  v1::ExecuteSummary summary;
  summary.set_stop_reason(v1::STOP_REASON_STORAGE);
  ASSERT_TRUE(store_->FinishRun("r1", v1::RUN_STATE_FAILED, summary, 0, 2).ok());
  run = store_->GetRun("r1");
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->progress().completed_cycles(), 2);
  EXPECT_DOUBLE_EQ(run->progress().measured_cycle_hz(), 2 / 1.0);
  EXPECT_EQ(run->progress().remaining_s(), 0.0);
  absl::StatusOr<std::vector<CycleCompleted>> rows = store_->ListCycles("r1", 1, 100);
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ(rows->back().cycle, 2);
  EXPECT_EQ(store_->ListCycles("nope", 1, 10).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(RunStoreTest, ADatabaseFromBeforeTheCycleRowsOpensWithItsRunsKept) {
  store_.reset();
  Remove();
  // The runs table as the last version wrote it: no progress columns.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "CREATE TABLE runs (run_id TEXT PRIMARY KEY, axis TEXT NOT NULL, state "
                         "TEXT NOT NULL, request_json TEXT NOT NULL, summary BLOB, created_at "
                         "TEXT NOT NULL, finished_at TEXT, idempotency_key TEXT UNIQUE, "
                         "telemetry_samples INTEGER NOT NULL DEFAULT 0);"
                         "INSERT INTO runs (run_id, axis, state, request_json, created_at) VALUES "
                         "('old', 'axis0', 'completed', '{}', '2026-01-01T00:00:00.000Z');",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  store_.reset();
  store_ = Open();
  ASSERT_NE(store_, nullptr);
  absl::StatusOr<v1::Run> run = store_->GetRun("old");
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->state(), v1::RUN_STATE_COMPLETED);
  EXPECT_EQ(run->progress().completed_cycles(), 0);
  // And it takes rows now; a second open finds the columns there.
  ASSERT_TRUE(store_->CreateRun("new", "axis0", "{}", "").ok());
  ASSERT_TRUE(store_->AppendTelemetry("new", 0, {}, {Row(1, 0.5)}).ok());
  store_.reset();
  store_ = Open();
  ASSERT_NE(store_, nullptr);
  EXPECT_EQ(store_->GetRun("new")->progress().completed_cycles(), 1);
}

}  // namespace
}  // namespace shuttle::server
