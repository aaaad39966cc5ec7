// The integrated-servo planner: max rate and stroke for rate are inverses,
// the closed form agrees with the reference integrator, vendor settings.
#include "shuttle/planner/servo_planner.h"

#include "gtest/gtest.h"
#include "shuttle/planner/reference_integrator.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

class BothModes : public ::testing::TestWithParam<PlannerMode> {};

TEST_P(BothModes, MaxRateAndStrokeForRateAreInverses) {
  const StageModel stage = ReferenceStage();
  ServoOptions options;
  options.planner.mode = GetParam();
  for (double stroke : {0.002, 0.015, 0.04, 0.1, 0.25}) {
    const auto rate = PlanMaxRate(stage, stroke, options);
    ASSERT_TRUE(rate.ok()) << rate.status();
    EXPECT_TRUE(NearRelative(rate->stroke_m, stroke, 1e-10)) << stroke;
    const auto back = PlanStrokeForRate(stage, rate->cycle_hz, options);
    ASSERT_TRUE(back.ok());
    EXPECT_TRUE(NearRelative(back->stroke_m, stroke, 1e-10)) << stroke;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, BothModes,
                         ::testing::Values(PlannerMode::kPaper, PlannerMode::kPhysical),
                         [](const auto& info) { return PlannerModeName(info.param); });

TEST(ServoPlanner, PhysicalMaxRateMatchesTheReferenceIntegrator) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  ServoOptions options;
  options.planner.mode = PlannerMode::kPhysical;
  for (double stroke : {0.015, 0.04, 0.1}) {
    const auto plan = PlanMaxRate(stage, stroke, options);
    ASSERT_TRUE(plan.ok());
    const double ref = ReferenceMaxRate(*env, stroke / stage.MetresPerRadian(), 1e-6);
    EXPECT_TRUE(NearRelative(plan->cycle_hz, ref, 1e-7)) << stroke;
  }
}

TEST(ServoPlanner, PaperSteppingStaysWithinAFewPercentOfExact) {
  const StageModel stage = ReferenceStage();
  ServoOptions paper, physical;
  physical.planner.mode = PlannerMode::kPhysical;
  for (double stroke : {0.015, 0.04, 0.1}) {
    const auto a = PlanMaxRate(stage, stroke, paper);
    const auto b = PlanMaxRate(stage, stroke, physical);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(NearRelative(a->cycle_hz, b->cycle_hz, 0.05)) << stroke;
  }
}

TEST(ServoPlanner, VendorSettingsFollowThePaper) {
  const StageModel stage = ReferenceStage();
  const auto plan = PlanMaxRate(stage, 0.015, {});
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->vendor_settings.distance_counts, 19200);
  EXPECT_EQ(plan->vendor_settings.vel_limit_rpm, 3000);
  // (5.65 - tau_c) / I_eff in rpm/s, the paper's 299,880 within 0.1 %.
  EXPECT_TRUE(NearRelative(plan->vendor_settings.acc_limit_rpm_s, 299880, 1e-3));
  EXPECT_EQ(plan->vendor_settings.dwell_ms, kDefaultDwellMs);
  EXPECT_GT(plan->prediction.predicted_cycle_hz, 0.0);
}

TEST(ServoPlanner, LongStrokesReachTheSpeedCapAndLeanOnTheFloor) {
  // Physical mode: the paper's 50 coarse steps can jump over the floor region.
  ServoOptions physical;
  physical.planner.mode = PlannerMode::kPhysical;
  const auto plan = PlanMaxRate(ReferenceStage(), 0.25, physical);
  ASSERT_TRUE(plan.ok());
  EXPECT_TRUE(plan->reaches_speed_cap);
  EXPECT_TRUE(plan->leans_on_torque_floor);
  EXPECT_EQ(plan->binding.limit, Limit::kSpeedCap);
  const auto paper = PlanMaxRate(ReferenceStage(), 0.25, {});
  ASSERT_TRUE(paper.ok());
  EXPECT_TRUE(paper->reaches_speed_cap);
  const auto short_plan = PlanMaxRate(ReferenceStage(), 0.005, physical);
  ASSERT_TRUE(short_plan.ok());
  EXPECT_FALSE(short_plan->reaches_speed_cap);
  EXPECT_FALSE(short_plan->leans_on_torque_floor);
  EXPECT_EQ(short_plan->binding.limit, Limit::kTorqueEnvelope);
}

TEST(ServoPlanner, LoadLowersTheRate) {
  ServoOptions options;
  double previous = 1e9;
  for (double lb : {0.0, 40.0, 80.0}) {
    const auto plan = PlanMaxRate(ReferenceStage(LbToKg(lb)), 0.04, options);
    ASSERT_TRUE(plan.ok());
    EXPECT_LT(plan->cycle_hz, previous) << lb << " lb";
    previous = plan->cycle_hz;
  }
}

}  // namespace
}  // namespace shuttle::planner
