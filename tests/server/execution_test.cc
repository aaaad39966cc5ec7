// The steps of an Execute, in-process: a real virtual axis on the
// accelerated clock, a real SQLite run store in a temporary file, and a
// recording event sink (the gRPC stream's stand-in; the wire itself is
// tested end to end in tests/integration).
#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "shuttle/server/motion/execution_steps.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "prometheus/registry.h"
#include "prometheus/text_serializer.h"
#include "shuttle/server/metrics/live_collector.h"
#include "shuttle/hal/virtual/virtual_axis.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"

namespace shuttle::server {
namespace {

using ::testing::HasSubstr;

// Keeps every event; can play a client that has gone away.
class RecordingSink final : public EventSink {
 public:
  bool Send(ExecutionEvent event) override {
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_back(std::move(event));
    return !gone_;
  }
  bool TrySend(ExecutionEvent event, bool& dropped) override {
    dropped = false;
    return Send(std::move(event));
  }
  void GoAway() { gone_ = true; }
  std::vector<ExecutionEvent> events() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<ExecutionEvent> events_;
  std::atomic<bool> gone_{false};
};

class ExecutionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_path_ = ::testing::TempDir() + "execution_test_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db";
    std::remove(db_path_.c_str());
    absl::StatusOr<std::unique_ptr<RunStore>> runs = RunStore::Open(db_path_);
    ASSERT_TRUE(runs.ok()) << runs.status();
    context_.runs = *std::move(runs);
    context_.records = std::make_unique<RecordWriter>(*context_.runs, 64);
    auto entry = std::make_unique<AxisEntry>();
    entry->name = "axis0";
    entry->backend = "virtual";
    entry->stage = planner::ReferenceStage();
    hal::virtual_stage::VirtualAxisConfig config;
    config.stage = entry->stage;
    config.clock = hal::virtual_stage::ClockMode::kAccelerated;
    entry->default_telemetry_hz = config.telemetry_rate_hz;
    absl::StatusOr<std::unique_ptr<hal::virtual_stage::VirtualAxis>> axis =
        hal::virtual_stage::VirtualAxis::Create(config);
    ASSERT_TRUE(axis.ok()) << axis.status();
    entry->axis = *std::move(axis);
    axis_ = entry.get();
    context_.axes.Add(std::move(entry));
  }
  void TearDown() override {
    context_.records.reset();
    context_.runs.reset();
    std::remove(db_path_.c_str());
  }

  // The reference case's max-rate settings at 4 cm, `cycles` times.
  ExecutionRequest Request(int cycles) const {
    const absl::StatusOr<planner::ServoPlan> plan =
        planner::PlanMaxRate(axis_->stage, {0.04, planner::ServoOptions{}});
    EXPECT_TRUE(plan.ok()) << plan.status();
    ExecutionRequest request;
    request.axis = "axis0";
    request.settings = plan->vendor_settings;
    request.cycles = cycles;
    request.request_json = "{}";
    return request;
  }

  ServiceContext context_;
  AxisEntry* axis_ = nullptr;
  std::string db_path_;
};

TEST_F(ExecutionTest, RunsRecordsAndSummarisesAMotion) {
  RecordingSink sink;
  std::atomic<int> no_stop{0};
  const absl::StatusOr<ExecutionSummary> summary =
      RunExecution(context_, Request(4), sink, no_stop);
  ASSERT_TRUE(summary.ok()) << summary.status();
  EXPECT_EQ(summary->stop_reason, StopReason::kCompleted) << summary->detail;
  EXPECT_EQ(summary->completed_cycles, 4);
  EXPECT_EQ(summary->axis_state, hal::AxisState::kReady);
  // Four cycles give three crossing-to-crossing periods, close to the prediction.
  EXPECT_GT(summary->measured_cycle_hz, 0.0);
  EXPECT_NEAR(summary->rate_error, 0.0, 0.05);
  const std::vector<ExecutionEvent> events = sink.events();
  ASSERT_GE(events.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<AcceptedMotion>(events.front()));
  EXPECT_TRUE(std::holds_alternative<ExecutionSummary>(events.back()));
  int cycles = 0;
  int64_t next_index = 0;
  for (const ExecutionEvent& e : events) {
    if (const auto* cycle = std::get_if<CycleCompleted>(&e)) {
      EXPECT_EQ(cycle->cycle, ++cycles);
      // Closed by the next crossing, but the last, closed by the motion's end.
      if (cycle->cycle < 4) {
        EXPECT_GT(cycle->period_s, 0.0);
      } else {
        EXPECT_EQ(cycle->period_s, 0.0);
      }
      EXPECT_GT(cycle->max_position_m - cycle->min_position_m, 0.0);
      EXPECT_GT(cycle->peak_torque_n_m, 0.0);
      EXPECT_GT(cycle->rms_torque_n_m, 0.0);
      EXPECT_LE(cycle->rms_torque_n_m, cycle->peak_torque_n_m);
      EXPECT_LE(cycle->max_following_error_m, summary->max_following_error_m);
    }
    if (const auto* batch = std::get_if<TelemetryBatch>(&e)) {
      EXPECT_EQ(batch->first_index, next_index);  // no gap
      next_index += static_cast<int64_t>(batch->samples.size());
    }
  }
  EXPECT_EQ(cycles, 4);  // one row a cycle
  EXPECT_EQ(next_index, summary->telemetry_samples);  // every recorded sample streamed
  const absl::StatusOr<v1::Run> run = context_.runs->GetRun(summary->run_id);
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->state(), v1::RUN_STATE_COMPLETED);
  EXPECT_EQ(run->summary().stop_reason(), v1::STOP_REASON_COMPLETED);
  EXPECT_EQ(run->telemetry_samples(), summary->telemetry_samples);
  // The record has the same rows, and its progress is of them.
  const absl::StatusOr<std::vector<CycleCompleted>> rows =
      context_.runs->ListCycles(summary->run_id, 1, 100);
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 4u);
  EXPECT_EQ(rows->back().cycle, 4);
  EXPECT_EQ(run->progress().completed_cycles(), 4);
  EXPECT_EQ(run->progress().requested_cycles(), 4);
  EXPECT_EQ(run->progress().last_cycle().cycle(), 4);
  EXPECT_EQ(run->progress().remaining_s(), 0.0);
  // Three closed periods, the same rate the summary measured.
  EXPECT_NEAR(run->progress().measured_cycle_hz(), summary->measured_cycle_hz, 1e-9);
  EXPECT_NEAR(run->progress().recent_cycle_hz(), summary->measured_cycle_hz, 1e-9);
  EXPECT_GT(run->progress().elapsed_s(), 0.0);
}

TEST_F(ExecutionTest, PrepareRefusesBadSettingsBeforeARecordOrMotion) {
  ExecutionRequest request = Request(1);
  request.settings.vel_limit_rpm = 1e9;
  const absl::StatusOr<PreparedMotion> prepared = PrepareMotion(context_, request);
  ASSERT_FALSE(prepared.ok());
  EXPECT_TRUE(absl::IsInvalidArgument(prepared.status()));
  EXPECT_THAT(std::string(prepared.status().message()), HasSubstr("vendor_settings.vel_limit_rpm"));
  const absl::StatusOr<std::vector<v1::Run>> runs = context_.runs->ListRuns(10, {});
  ASSERT_TRUE(runs.ok());
  EXPECT_TRUE(runs->empty());
  EXPECT_FALSE(axis_->owned.load());  // the lease went with the refusal
  EXPECT_EQ(axis_->axis->ReadStatus().state, hal::AxisState::kDisabled);  // not even enabled
}

TEST_F(ExecutionTest, PrepareHoldsTheAxisEnablesItAndPredicts) {
  absl::StatusOr<PreparedMotion> prepared = PrepareMotion(context_, Request(2));
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_TRUE(axis_->owned.load());
  EXPECT_EQ(prepared->before.state, hal::AxisState::kReady);
  EXPECT_GT(prepared->prediction.predicted_cycle_hz, 0.0);
  EXPECT_EQ(prepared->move.cycles, 2);
  // A second motion on the held axis is refused as busy.
  const absl::StatusOr<PreparedMotion> second = PrepareMotion(context_, Request(2));
  EXPECT_TRUE(absl::IsAborted(second.status())) << second.status();
}

TEST_F(ExecutionTest, AClientThatGoesAwayStopsTheMotionAsCancelled) {
  RecordingSink sink;
  sink.GoAway();  // the accepted event is the last it takes
  std::atomic<int> no_stop{0};
  const absl::StatusOr<ExecutionSummary> summary =
      RunExecution(context_, Request(200), sink, no_stop);
  ASSERT_TRUE(summary.ok()) << summary.status();
  EXPECT_EQ(summary->stop_reason, StopReason::kCancelled);
  EXPECT_LT(summary->completed_cycles, 200);
  EXPECT_EQ(axis_->axis->ReadStatus().state, hal::AxisState::kReady);  // ramped, not faulted
  const absl::StatusOr<v1::Run> run = context_.runs->GetRun(summary->run_id);
  ASSERT_TRUE(run.ok());
  EXPECT_EQ(run->state(), v1::RUN_STATE_CANCELLED);
}

TEST_F(ExecutionTest, AStopCauseSetBeforeTheLoopEndsItWithThatReason) {
  RecordingSink sink;
  std::atomic<int> deadline{static_cast<int>(StopCause::kDeadline)};
  const absl::StatusOr<ExecutionSummary> summary =
      RunExecution(context_, Request(200), sink, deadline);
  ASSERT_TRUE(summary.ok()) << summary.status();
  EXPECT_EQ(summary->stop_reason, StopReason::kDeadline);
  EXPECT_TRUE(absl::IsDeadlineExceeded(StatusOfSummary(*summary)));
}

// EndOfMotion, branch by branch, in its order of precedence.
// The metrics count the cycles the axis counted and the run's stop reason,
// and the live figures read the axis's state and the record's disk.
TEST_F(ExecutionTest, CountsTheAxisCyclesAndTheStopReasonInTheMetrics) {
  RecordingSink sink;
  std::atomic<int> no_stop{0};
  const absl::StatusOr<ExecutionSummary> summary =
      RunExecution(context_, Request(7), sink, no_stop);
  ASSERT_TRUE(summary.ok()) << summary.status();
  ASSERT_EQ(summary->completed_cycles, 7);
  const std::string counted =
      prometheus::TextSerializer().Serialize(context_.metrics->registry()->Collect());
  EXPECT_THAT(counted, HasSubstr("shuttle_axis_cycles_total{axis=\"axis0\"} 7\n"));
  EXPECT_THAT(counted,
              HasSubstr("shuttle_runs_finished_total{axis=\"axis0\",reason=\"completed\"} 1\n"));
  EXPECT_THAT(counted, HasSubstr("shuttle_runs_running{axis=\"axis0\"} 0\n"));
  const std::string live = prometheus::TextSerializer().Serialize(LiveCollector(context_).Collect());
  EXPECT_THAT(live, HasSubstr("shuttle_axis_state{axis=\"axis0\",state=\"ready\"} 1\n"));
  EXPECT_THAT(live, HasSubstr("shuttle_axis_state{axis=\"axis0\",state=\"moving\"} 0\n"));
  EXPECT_THAT(live, HasSubstr("shuttle_axis_busy{axis=\"axis0\"} 0\n"));
  EXPECT_THAT(live, HasSubstr("shuttle_axis_faults_total{axis=\"axis0\"} 0\n"));
  EXPECT_THAT(live, HasSubstr("shuttle_record_queue_batches 0\n"));
}

TEST(EndOfMotion, TakesTheLoopsReasonThenTheAxisThenTheCycles) {
  hal::AxisStatus status;
  status.state = hal::AxisState::kFaulted;
  status.fault = "tracking";
  status.completed_cycles = 5;
  const StopOutcome storage{StopReason::kStorage, "disk full"};
  EXPECT_EQ(EndOfMotion(storage, status, 5, true, true).reason, StopReason::kStorage);
  EXPECT_EQ(EndOfMotion(std::nullopt, status, 5, true, true).reason, StopReason::kFault);
  EXPECT_EQ(EndOfMotion(std::nullopt, status, 5, true, true).detail, "tracking");
  status.state = hal::AxisState::kEStopped;
  EXPECT_EQ(EndOfMotion(std::nullopt, status, 5, true, true).reason, StopReason::kEStop);
  status.state = hal::AxisState::kReady;
  EXPECT_EQ(EndOfMotion(std::nullopt, status, 5, true, true).reason, StopReason::kCompleted);
  const StopOutcome stopped = EndOfMotion(std::nullopt, status, 6, true, true);
  EXPECT_EQ(stopped.reason, StopReason::kStopped);
  EXPECT_EQ(stopped.detail, "an operator's Stop after 5 of 6 cycles");
  EXPECT_EQ(EndOfMotion(std::nullopt, status, 6, false, true).reason, StopReason::kShutdown);
  EXPECT_EQ(EndOfMotion(std::nullopt, status, 6, false, false).detail, "tracking");  // its fault
  status.fault.clear();
  const StopOutcome error = EndOfMotion(std::nullopt, status, 6, false, false);
  EXPECT_EQ(error.reason, StopReason::kError);
  EXPECT_EQ(error.detail, "the axis stopped before its last cycle");
}

}  // namespace
}  // namespace shuttle::server
