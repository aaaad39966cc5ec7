// The metrics' own arithmetic, on their exposition text: cycles counted once
// however often the axis's count is reported, a resumed run's earlier
// cycles, the measured rate as the mean of the last 10 periods, gauges back
// to 0 when the motion ends, RPCs by code with refusals apart, the method
// label bounded. (An Execute counted as its axis counted it:
// execution_test.cc.)
#include <set>
#include <string>

#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "gtest/gtest.h"
#include "prometheus/registry.h"
#include "prometheus/text_serializer.h"
#include "shuttle/server/metrics/rpc_metrics.h"
#include "shuttle/server/metrics/server_metrics.h"

namespace shuttle::server {
namespace {

using ::testing::HasSubstr;

std::string Exposition(const ServerMetrics& metrics) {
  return prometheus::TextSerializer().Serialize(metrics.registry()->Collect());
}

TEST(ServerMetrics, CountsEachCycleOnceAndAResumedRunsEarlierOnes) {
  ServerMetrics metrics;
  AxisMetrics& axis = metrics.ForAxis("axis0");
  axis.RunCreated();
  axis.MotionStarted(2.5, 100, 40);  // resumed after 40 cycles
  axis.MotionCompleted(3);
  axis.MotionCompleted(3);  // read again: nothing new
  axis.MotionCompleted(2);  // never down
  axis.MotionCompleted(5);
  std::string text = Exposition(metrics);
  EXPECT_THAT(text, HasSubstr("shuttle_axis_cycles_total{axis=\"axis0\"} 5\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_run_cycles_done{axis=\"axis0\"} 45\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_run_cycles_requested{axis=\"axis0\"} 100\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_axis_predicted_cycle_hz{axis=\"axis0\"} 2.5\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_runs_running{axis=\"axis0\"} 1\n"));
  axis.MotionEnded();
  axis.RunFinished(StopReason::kLimit);
  // The next motion starts its own count; the counter goes on.
  axis.RunCreated();
  axis.MotionStarted(2.5, 10, 0);
  axis.MotionCompleted(10);
  axis.MotionEnded();
  axis.RunFinished(StopReason::kCompleted);
  text = Exposition(metrics);
  EXPECT_THAT(text, HasSubstr("shuttle_axis_cycles_total{axis=\"axis0\"} 15\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_runs_started_total{axis=\"axis0\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_runs_finished_total{axis=\"axis0\",reason=\"limit\"} 1\n"));
  EXPECT_THAT(text,
              HasSubstr("shuttle_runs_finished_total{axis=\"axis0\",reason=\"completed\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_runs_running{axis=\"axis0\"} 0\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_axis_predicted_cycle_hz{axis=\"axis0\"} 0\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_run_cycles_done{axis=\"axis0\"} 0\n"));
}

TEST(ServerMetrics, TheMeasuredRateIsTheMeanPeriodOfTheLastTenCycles) {
  ServerMetrics metrics;
  AxisMetrics& axis = metrics.ForAxis("a");
  axis.MotionStarted(2.0, 100, 0);
  for (int i = 0; i < 10; ++i) axis.CycleClosed(1.0, 0.001, 2.0);  // 1 Hz
  EXPECT_THAT(Exposition(metrics), HasSubstr("shuttle_axis_measured_cycle_hz{axis=\"a\"} 1\n"));
  for (int i = 0; i < 5; ++i) axis.CycleClosed(0.25, 0.002, 3.0);  // five at 4 Hz
  // 10 / (5 x 1 s + 5 x 0.25 s) = 1.6 Hz
  EXPECT_THAT(Exposition(metrics), HasSubstr("shuttle_axis_measured_cycle_hz{axis=\"a\"} 1.6\n"));
  axis.CycleClosed(0.0, 0.003, 4.0);  // closed by the motion's end: no period
  const std::string text = Exposition(metrics);
  EXPECT_THAT(text, HasSubstr("shuttle_axis_measured_cycle_hz{axis=\"a\"} 1.6\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_axis_following_error_max_meters{axis=\"a\"} 0.003\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_axis_peak_torque_newton_meters{axis=\"a\"} 4\n"));
}

TEST(ServerMetrics, CountsRpcsByCodeAndRefusalsApart) {
  ServerMetrics metrics;
  metrics.RpcHandled("/shuttle.v1.Motion/Plan", "OK", 0.0002);
  metrics.RpcHandled("/shuttle.v1.Motion/Plan", "OK", 0.002);
  metrics.RpcHandled("/shuttle.v1.Motion/Plan", "RESOURCE_EXHAUSTED", 0.00001);
  const std::string text = Exposition(metrics);
  EXPECT_THAT(text, HasSubstr("shuttle_rpc_handled_total{code=\"OK\",method=\"/shuttle.v1.Motion/"
                              "Plan\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_rpc_handled_total{code=\"RESOURCE_EXHAUSTED\",method=\"/"
                              "shuttle.v1.Motion/Plan\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_rpc_refused_total{method=\"/shuttle.v1.Motion/Plan\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_rpc_handling_seconds_count{method=\"/shuttle.v1.Motion/"
                              "Plan\"} 3\n"));
  EXPECT_THAT(text, HasSubstr("shuttle_rpc_handling_seconds_bucket{method=\"/shuttle.v1.Motion/"
                              "Plan\",le=\"0.00025\"} 2\n"));
}

TEST(RpcMetrics, TheMethodLabelIsAServedMethodOrOther) {
  const std::set<std::string> names = ServedMethodNames();
  EXPECT_EQ(names.count("/shuttle.v1.Motion/Plan"), 1u);
  EXPECT_EQ(names.count("/shuttle.v1.Motion/Execute"), 1u);
  EXPECT_EQ(names.count("/shuttle.v1.Motion/WatchRun"), 1u);
  EXPECT_EQ(names.count("/grpc.health.v1.Health/Check"), 1u);
  EXPECT_EQ(names.count("/shuttle.v1.Motion/NoSuchMethod"), 0u);
  // Every Motion method, and the three others.
  const google::protobuf::ServiceDescriptor* motion =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName("shuttle.v1.Motion");
  ASSERT_NE(motion, nullptr);
  EXPECT_EQ(names.size(), static_cast<size_t>(motion->method_count()) + 3);
}

}  // namespace
}  // namespace shuttle::server
