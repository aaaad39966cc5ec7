// Flags to requests: goal selection, unit conversion, usage errors.
#include "cli/requests.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace shuttle::cli {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

PlanFlags Goal(const std::string& stroke, const std::string& rate) {
  PlanFlags flags;
  flags.goal.stroke = stroke;
  flags.goal.rate = rate;
  return flags;
}

TEST(BuildPlanRequest, StrokeAloneIsMaxRate) {
  PlanFlags flags = Goal("1.5cm", "");
  flags.stage.load = "40lb";
  flags.options.mode = "physical";
  absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(flags);
  ASSERT_TRUE(request.ok()) << request.status();
  ASSERT_EQ(request->goal_case(), v1::PlanRequest::kMaxRate);
  EXPECT_DOUBLE_EQ(request->max_rate().stroke_m(), 0.015);
  EXPECT_NEAR(request->stage().load_kg(), 18.1436948, 1e-7);
  EXPECT_EQ(request->options().mode(), v1::PLANNER_MODE_PHYSICAL);
  EXPECT_FALSE(request->options().has_friction());  // not set: the server's default
  EXPECT_FALSE(request->options().has_dwell_ms());
}

TEST(BuildPlanRequest, RateMaxWithStrokeIsMaxRate) {
  absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(Goal("4cm", "max"));
  ASSERT_TRUE(request.ok()) << request.status();
  EXPECT_EQ(request->goal_case(), v1::PlanRequest::kMaxRate);
}

TEST(BuildPlanRequest, RateAndStrokeIsFixedRate) {
  PlanFlags flags = Goal("4cm", "2hz");
  flags.goal.profile = "trapezoidal";
  flags.options.mode = "paper";
  flags.options.torque_level = "rated";
  flags.options.no_friction = true;
  flags.options.nodes = 400;
  flags.options.dwell = "2ms";
  absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(flags);
  ASSERT_TRUE(request.ok()) << request.status();
  ASSERT_EQ(request->goal_case(), v1::PlanRequest::kFixedRate);
  EXPECT_DOUBLE_EQ(request->fixed_rate().stroke_m(), 0.04);
  EXPECT_DOUBLE_EQ(request->fixed_rate().cycle_hz(), 2.0);
  EXPECT_EQ(request->fixed_rate().profile(), v1::PROFILE_SHAPE_TRAPEZOIDAL);
  EXPECT_EQ(request->options().mode(), v1::PLANNER_MODE_PAPER);
  EXPECT_EQ(request->options().torque_level(), v1::TORQUE_LEVEL_RATED);
  EXPECT_TRUE(request->options().has_friction());
  EXPECT_FALSE(request->options().friction());
  EXPECT_EQ(request->options().nodes(), 400);
  EXPECT_DOUBLE_EQ(request->options().dwell_ms(), 2.0);
}

TEST(BuildPlanRequest, RateAloneIsStrokeForRate) {
  absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(Goal("", "2hz"));
  ASSERT_TRUE(request.ok()) << request.status();
  ASSERT_EQ(request->goal_case(), v1::PlanRequest::kStrokeForRate);
  EXPECT_DOUBLE_EQ(request->stroke_for_rate().cycle_hz(), 2.0);
}

TEST(BuildPlanRequest, PredictTakesVendorSettings) {
  PlanFlags flags;
  flags.goal.predict = true;
  flags.goal.counts = "19200";
  flags.goal.vel_limit = "3000rpm";
  flags.goal.acc_limit = "299880rpm/s";
  flags.options.dwell = "1ms";
  absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(flags);
  ASSERT_TRUE(request.ok()) << request.status();
  ASSERT_EQ(request->goal_case(), v1::PlanRequest::kPredict);
  const v1::VendorSettings& vendor = request->predict().vendor_settings();
  EXPECT_EQ(vendor.distance_counts(), 19200);
  EXPECT_DOUBLE_EQ(vendor.vel_limit_rpm(), 3000.0);
  EXPECT_DOUBLE_EQ(vendor.acc_limit_rpm_s(), 299880.0);
  EXPECT_DOUBLE_EQ(vendor.dwell_ms(), 1.0);
  // Without --dwell the vendor dwell is PlanOptions' default, 1 ms.
  flags.options.dwell.clear();
  request = BuildPlanRequest(flags);
  ASSERT_TRUE(request.ok());
  EXPECT_DOUBLE_EQ(request->predict().vendor_settings().dwell_ms(), 1.0);
}

TEST(BuildPlanRequest, UsageErrorsNameTheFlag) {
  const auto message = [](const PlanFlags& flags) {
    absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(flags);
    EXPECT_FALSE(request.ok());
    return std::string(request.status().message());
  };
  EXPECT_THAT(message(Goal("", "")), HasSubstr("--stroke"));
  EXPECT_THAT(message(Goal("", "max")), HasSubstr("--rate: max needs --stroke"));
  EXPECT_THAT(message(Goal("4furlongs", "")), HasSubstr("--stroke: '4furlongs'"));
  EXPECT_THAT(message(Goal("4cm", "2kg")), HasSubstr("--rate"));
  PlanFlags profile = Goal("4cm", "");
  profile.goal.profile = "trapezoidal";
  EXPECT_THAT(message(profile), HasSubstr("fixed-rate"));
  PlanFlags counts = Goal("", "");
  counts.goal.counts = "100";
  EXPECT_THAT(message(counts), HasSubstr("--predict"));
  PlanFlags partial;
  partial.goal.predict = true;
  partial.goal.counts = "100";
  EXPECT_THAT(message(partial), HasSubstr("--vel-limit"));
  PlanFlags mode = Goal("4cm", "");
  mode.options.mode = "fast";
  EXPECT_THAT(message(mode), HasSubstr("--mode"));
  PlanFlags bad_counts;
  bad_counts.goal.predict = true;
  bad_counts.goal.counts = "19200.5";
  bad_counts.goal.vel_limit = "1";
  bad_counts.goal.acc_limit = "1";
  EXPECT_THAT(message(bad_counts), HasSubstr("--counts"));
}

TEST(BuildExecuteRequest, RawVendorSettings) {
  ExecuteFlags flags;
  flags.cycles = 10;
  flags.axis = "x";
  flags.idempotency_key = "k1";
  flags.plan.goal.counts = "19200";
  flags.plan.goal.vel_limit = "3000rpm";
  flags.plan.goal.acc_limit = "299880rpm/s";
  flags.plan.options.dwell = "1ms";
  absl::StatusOr<v1::ExecuteRequest> request = BuildExecuteRequest(flags);
  ASSERT_TRUE(request.ok()) << request.status();
  EXPECT_EQ(request->motion_case(), v1::ExecuteRequest::kVendorSettings);
  EXPECT_EQ(request->vendor_settings().distance_counts(), 19200);
  EXPECT_EQ(request->cycles(), 10);
  EXPECT_EQ(request->axis(), "x");
  EXPECT_EQ(request->idempotency_key(), "k1");
}

TEST(BuildExecuteRequest, MaxRatePlan) {
  ExecuteFlags flags;
  flags.cycles = 10;
  flags.plan = Goal("4cm", "max");
  flags.telemetry_rate = "100hz";
  absl::StatusOr<v1::ExecuteRequest> request = BuildExecuteRequest(flags);
  ASSERT_TRUE(request.ok()) << request.status();
  ASSERT_EQ(request->motion_case(), v1::ExecuteRequest::kPlan);
  EXPECT_EQ(request->plan().goal_case(), v1::PlanRequest::kMaxRate);
  EXPECT_DOUBLE_EQ(request->telemetry_hz(), 100.0);
}

TEST(BuildExecuteRequest, UsageErrors) {
  ExecuteFlags flags;
  flags.plan = Goal("4cm", "max");
  EXPECT_FALSE(BuildExecuteRequest(flags).ok());  // no --cycles
  flags.cycles = 5;
  flags.plan = Goal("4cm", "2hz");  // fixed rate: the settings that keep it
  ASSERT_TRUE(BuildExecuteRequest(flags).ok());
  EXPECT_TRUE(BuildExecuteRequest(flags)->plan().has_fixed_rate());
  flags.plan.goal.duty = "continuous";  // a duty is for a max rate
  EXPECT_THAT(std::string(BuildExecuteRequest(flags).status().message()), HasSubstr("--duty"));
  flags.plan = Goal("4cm", "max");
  flags.plan.goal.allow_shorter_stroke = true;  // for a fixed rate
  EXPECT_THAT(std::string(BuildExecuteRequest(flags).status().message()),
              HasSubstr("--allow-shorter-stroke"));
  flags.plan = Goal("4cm", "");
  flags.plan.goal.counts = "100";  // both kinds of motion
  EXPECT_FALSE(BuildExecuteRequest(flags).ok());
}

TEST(BuildSweepRequest, RangeOfStrokesListOfLoads) {
  SweepFlags flags;
  flags.strokes = "1.5cm:10cm:0.5cm";
  flags.loads = "0,40lb,80lb";
  flags.options.mode = "physical";
  absl::StatusOr<v1::SweepRequest> request = BuildSweepRequest(flags);
  ASSERT_TRUE(request.ok()) << request.status();
  EXPECT_TRUE(request->has_stroke_range());
  EXPECT_DOUBLE_EQ(request->stroke_range().start(), 0.015);
  EXPECT_DOUBLE_EQ(request->stroke_range().stop(), 0.10);
  EXPECT_DOUBLE_EQ(request->stroke_range().step(), 0.005);
  EXPECT_EQ(request->strokes_m_size(), 0);
  EXPECT_THAT(request->loads_kg(),
              ElementsAre(0.0, DoubleNear(18.1436948, 1e-7), DoubleNear(36.2873896, 1e-7)));
  EXPECT_FALSE(request->execute());
}

TEST(BuildSweepRequest, ListsRangesOfLoadsExecuteAndFixedRate) {
  SweepFlags flags;
  flags.strokes = "2cm,4cm";
  flags.loads = "0:20kg:10kg";
  flags.motors = "m1, m2";
  flags.execute = true;
  flags.cycles = 5;
  absl::StatusOr<v1::SweepRequest> request = BuildSweepRequest(flags);
  ASSERT_TRUE(request.ok()) << request.status();
  EXPECT_THAT(request->strokes_m(), ElementsAre(0.02, 0.04));
  EXPECT_THAT(request->loads_kg(), ElementsAre(0.0, 10.0, 20.0));
  EXPECT_THAT(request->motors(), ElementsAre("m1", "m2"));
  EXPECT_TRUE(request->execute());
  EXPECT_EQ(request->cycles(), 5);

  SweepFlags fixed;
  fixed.strokes = "4cm";
  fixed.rate = "2hz";
  fixed.profiles = "trapezoidal,cycloidal";
  request = BuildSweepRequest(fixed);
  ASSERT_TRUE(request.ok()) << request.status();
  EXPECT_DOUBLE_EQ(request->cycle_hz(), 2.0);
  EXPECT_THAT(request->profiles(),
              ElementsAre(v1::PROFILE_SHAPE_TRAPEZOIDAL, v1::PROFILE_SHAPE_CYCLOIDAL));
}

TEST(BuildSweepRequest, UsageErrors) {
  SweepFlags flags;
  EXPECT_FALSE(BuildSweepRequest(flags).ok());  // no strokes
  flags.strokes = "4cm";
  flags.execute = true;
  EXPECT_THAT(std::string(BuildSweepRequest(flags).status().message()), HasSubstr("--cycles"));
  flags.execute = false;
  flags.cycles = 3;
  EXPECT_FALSE(BuildSweepRequest(flags).ok());  // --cycles without --execute
  flags.cycles = 0;
  flags.profiles = "quintic";
  EXPECT_THAT(std::string(BuildSweepRequest(flags).status().message()), HasSubstr("--rate"));
}

TEST(BuildStopRequest, KindsAndClear) {
  absl::StatusOr<v1::StopRequest> request = BuildStopRequest("axis1", "", false);
  ASSERT_TRUE(request.ok());
  EXPECT_EQ(request->kind(), v1::StopRequest::KIND_RAMP);
  EXPECT_EQ(request->axis(), "axis1");
  request = BuildStopRequest("", "estop", false);
  ASSERT_TRUE(request.ok());
  EXPECT_EQ(request->kind(), v1::StopRequest::KIND_ESTOP);
  request = BuildStopRequest("", "", true);
  ASSERT_TRUE(request.ok());
  EXPECT_TRUE(request->clear());
  EXPECT_FALSE(BuildStopRequest("", "estop", true).ok());
  EXPECT_FALSE(BuildStopRequest("", "gentle", false).ok());
}

}  // namespace
}  // namespace shuttle::cli
