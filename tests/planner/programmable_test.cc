// What can be programmed: the bisections behind a plan's recommendation,
// on the reference stage and its envelope, each checked against the plans
// and predictions it searches over.
#include "shuttle/planner/programmable.h"

#include "gtest/gtest.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/reference_stage.h"

namespace shuttle::planner {
namespace {

class ProgrammableTest : public ::testing::Test {
 protected:
  const StageModel stage_ = ReferenceStage();
  const ServoOptions options_;
  const TorqueEnvelope envelope_ = *TorqueEnvelope::Create(stage_, options_.planner.envelope);
};

TEST_F(ProgrammableTest, TheMaxRateAtAStrokeIsItsPlansPrediction) {
  const absl::StatusOr<double> hz = MaxProgrammableRateHz(stage_, envelope_, options_, 0.04);
  ASSERT_TRUE(hz.ok()) << hz.status();
  const absl::StatusOr<ServoPlan> plan = PlanMaxRate(stage_, envelope_, {0.04, options_});
  ASSERT_TRUE(plan.ok());
  EXPECT_DOUBLE_EQ(*hz, plan->prediction.predicted_cycle_hz);
  EXPECT_FALSE(MaxProgrammableRateHz(stage_, envelope_, options_, 10.0).ok());  // past the travel
}

TEST_F(ProgrammableTest, TheLongestStrokeAtARateIsTheBoundaryOfWhatReachesIt) {
  for (double rate_hz : {1.0, 2.0, 3.0, 5.0}) {
    const absl::StatusOr<double> stroke =
        MaxProgrammableStrokeM(stage_, envelope_, options_, rate_hz);
    ASSERT_TRUE(stroke.ok()) << stroke.status();
    ASSERT_GT(*stroke, 0.0) << rate_hz;
    // At the stroke the rate is reached; a little longer, it is not.
    EXPECT_GE(*MaxProgrammableRateHz(stage_, envelope_, options_, *stroke), rate_hz) << rate_hz;
    const absl::StatusOr<double> longer =
        MaxProgrammableRateHz(stage_, envelope_, options_, *stroke * (1.0 + 1e-4));
    if (longer.ok()) {
      EXPECT_LT(*longer, rate_hz) << rate_hz;
    }
  }
  // Strokes shrink as rates grow.
  EXPECT_GT(*MaxProgrammableStrokeM(stage_, envelope_, options_, 2.0),
            *MaxProgrammableStrokeM(stage_, envelope_, options_, 3.0));
}

TEST_F(ProgrammableTest, TheProfilesMaxRateKeepsItsStrokeAndNoMore) {
  FixedRateRequest request;
  request.stroke_m = 0.04;
  request.cycle_hz = 3.0;  // past what the trapezoid keeps at 4 cm
  const double hz = ProfileMaxRateHz(stage_, request);
  ASSERT_GT(hz, 0.0);
  ASSERT_LT(hz, 3.0);
  FixedRateRequest at = request;
  at.cycle_hz = hz;
  EXPECT_EQ(PlanFixedRate(stage_, at)->branch, Branch::kRealTorque);
  at.cycle_hz = hz * (1.0 + 1e-3);
  EXPECT_EQ(PlanFixedRate(stage_, at)->branch, Branch::kMaxToReal);
}

TEST_F(ProgrammableTest, TrackingLimitedSettingsLagWithinTheLimitAndAsFastAsThatAllows) {
  const ServoPlan plan = *PlanMaxRate(stage_, envelope_, {0.04, options_});
  const double max_lag = LagCounts(stage_, envelope_, plan.vendor_settings, plan.prediction);
  ASSERT_GT(max_lag, 100.0) << "the max-rate settings lag on the reference stage";
  FeasibleSettingsRequest f;
  f.stroke_m = 0.04;
  const FeasibleSettings followable = *PlanFeasibleSettings(stage_, envelope_, f);
  EXPECT_LT(LagCounts(stage_, envelope_, followable.settings, followable.prediction), 1.0);
  const double limit = 0.5 * max_lag;
  const VendorSettings chosen =
      TrackingLimitedSettings(stage_, envelope_, followable.settings, plan.vendor_settings, limit);
  const VendorPrediction prediction = PredictOnEnvelope(stage_, envelope_, chosen);
  EXPECT_LE(LagCounts(stage_, envelope_, chosen, prediction), limit);
  EXPECT_GT(prediction.predicted_cycle_hz, followable.prediction.predicted_cycle_hz);
  EXPECT_LT(prediction.predicted_cycle_hz, plan.prediction.predicted_cycle_hz);
  EXPECT_EQ(chosen.distance_counts, plan.vendor_settings.distance_counts);
}

}  // namespace
}  // namespace shuttle::planner
