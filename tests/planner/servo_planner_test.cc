// The integrated-servo planner: max rate and stroke for rate are inverses,
// the closed form agrees with the reference integrator, vendor settings.
#include "shuttle/planner/servo_planner.h"

#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"
#include "shuttle/testing/reference_integrator.h"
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
    const auto rate = PlanMaxRate(stage, {stroke, options});
    ASSERT_TRUE(rate.ok()) << rate.status();
    EXPECT_TRUE(NearRelative(rate->stroke_m, stroke, 1e-10)) << stroke;
    const auto back = PlanStrokeForRate(stage, {rate->cycle_hz, options});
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
    const auto plan = PlanMaxRate(stage, {stroke, options});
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
    const auto a = PlanMaxRate(stage, {stroke, paper});
    const auto b = PlanMaxRate(stage, {stroke, physical});
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(NearRelative(a->cycle_hz, b->cycle_hz, 0.05)) << stroke;
  }
}

TEST(ServoPlanner, VendorSettingsFollowThePaper) {
  const StageModel stage = ReferenceStage();
  const auto plan = PlanMaxRate(stage, {0.015, {}});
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
  const auto plan = PlanMaxRate(ReferenceStage(), {0.25, physical});
  ASSERT_TRUE(plan.ok());
  EXPECT_TRUE(plan->reaches_speed_cap);
  EXPECT_TRUE(plan->leans_on_torque_floor);
  EXPECT_EQ(plan->binding.limit, Limit::kSpeedCap);
  const auto paper = PlanMaxRate(ReferenceStage(), {0.25, {}});
  ASSERT_TRUE(paper.ok());
  EXPECT_TRUE(paper->reaches_speed_cap);
  const auto short_plan = PlanMaxRate(ReferenceStage(), {0.005, physical});
  ASSERT_TRUE(short_plan.ok());
  EXPECT_FALSE(short_plan->reaches_speed_cap);
  EXPECT_FALSE(short_plan->leans_on_torque_floor);
  EXPECT_EQ(short_plan->binding.limit, Limit::kTorqueEnvelope);
}

TEST(ServoPlanner, LoadLowersTheRate) {
  ServoOptions options;
  double previous = 1e9;
  for (double lb : {0.0, 40.0, 80.0}) {
    const auto plan = PlanMaxRate(ReferenceStage(LbToKg(lb)), {0.04, options});
    ASSERT_TRUE(plan.ok());
    EXPECT_LT(plan->cycle_hz, previous) << lb << " lb";
    previous = plan->cycle_hz;
  }
}

// The paper-mode max rate of the reference stage before its solve became a
// Newton solve (bracketed Brent to 1e-13 then; commit 9333f8b): load [kg],
// stroke [m], cycle rate [Hz], peak speed [rpm], distance counts. The
// paper's discretisation is unchanged, so the numbers are the same to
// rounding.
TEST(ServoPlanner, PaperModeMaxRateKeepsItsNumbers) {
  struct Golden {
    double load_kg, stroke_m, cycle_hz, peak_speed_rpm;
    int64_t counts;
  };
  const Golden table[] = {
      {0, 0.014999999999999999, 6.3183214223585145, 2709.0191992029304, 19200},
      {0, 0.02, 4.9563325302527801, 2769.5529504803662, 25600},
      {0, 0.029999999999999999, 3.4962654449799828, 2886.2938170668012, 38400},
      {0, 0.040000000000000001, 2.7264048321727792, 2999.0299050138938, 51200},
      {0, 0.050000000000000003, 2.2424191731737415, 3000, 64000},
      {0, 0.059999999999999998, 1.9054458025410128, 3000, 76800},
      {0, 0.080000000000000002, 1.4653491847181759, 3000, 102400},
      {0, 0.10000000000000001, 1.2011076347356107, 3000, 128000},
      {18.140000000000001, 0.014999999999999999, 6.2531325488350324, 2698.057146231235, 19200},
      {18.140000000000001, 0.02, 4.9099576432243506, 2754.9463846557824, 25600},
      {18.140000000000001, 0.029999999999999999, 3.4677487906840243, 2865.864717369655, 38400},
      {18.140000000000001, 0.040000000000000001, 2.7033172805129682, 2972.2230246617046, 51200},
      {18.140000000000001, 0.050000000000000003, 2.2263620361397556, 3000, 64000},
      {18.140000000000001, 0.059999999999999998, 1.8936582296143325, 3000, 76800},
      {18.140000000000001, 0.080000000000000002, 1.4586091687684646, 3000, 102400},
      {18.140000000000001, 0.10000000000000001, 1.197932559805349, 3000, 128000},
      {36.289999999999999, 0.014999999999999999, 6.1896960487216246, 2688.1116028086285, 19200},
      {36.289999999999999, 0.02, 4.8670447881125245, 2742.1478867646865, 25600},
      {36.289999999999999, 0.029999999999999999, 3.4396511665897207, 2847.0726264561599, 38400},
      {36.289999999999999, 0.040000000000000001, 2.6822415569945184, 2948.2964659205995, 51200},
      {36.289999999999999, 0.050000000000000003, 2.2113505388491581, 3000, 64000},
      {36.289999999999999, 0.059999999999999998, 1.8812664511220911, 3000, 76800},
      {36.289999999999999, 0.080000000000000002, 1.4496919716868812, 3000, 102400},
      {36.289999999999999, 0.10000000000000001, 1.1931010892938325, 3000, 128000},
  };
  for (const Golden& g : table) {
    StageModel stage = ReferenceStage();
    stage.load_mass_kg = g.load_kg;
    const absl::StatusOr<ServoPlan> plan = PlanMaxRate(stage, {g.stroke_m, ServoOptions()});
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_TRUE(NearRelative(plan->cycle_hz, g.cycle_hz, 1e-12))
        << g.load_kg << " kg, " << g.stroke_m << " m: " << plan->cycle_hz;
    EXPECT_TRUE(NearRelative(plan->peak_speed_rpm, g.peak_speed_rpm, 1e-12)) << g.stroke_m;
    EXPECT_EQ(plan->vendor_settings.distance_counts, g.counts) << g.stroke_m;
  }
}

}  // namespace
}  // namespace shuttle::planner
