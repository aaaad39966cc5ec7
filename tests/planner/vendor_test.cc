// Prediction of the achieved cycle rate for vendor settings.
#include "shuttle/planner/vendor.h"

#include "gtest/gtest.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"
#include "shuttle/testing/reference_integrator.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

TEST(Counts, RoundTripThroughTheStroke) {
  const StageModel stage = ReferenceStage();
  EXPECT_EQ(StrokeToCounts(stage, 0.015), 19200);
  EXPECT_DOUBLE_EQ(CountsToStroke(stage, 19200), 0.015);
  for (int64_t counts : {1, 7, 19200, 51200, 128001}) {
    EXPECT_EQ(StrokeToCounts(stage, CountsToStroke(stage, counts)), counts);
  }
}

// On a Plan's own envelope the prediction is the one that builds its own,
// bit for bit, and refuses the same settings naming the same fields.
TEST(VendorPrediction, OnAPrebuiltEnvelopeItIsTheSamePrediction) {
  const StageModel stage = ReferenceStage();
  const absl::StatusOr<TorqueEnvelope> envelope = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(envelope.ok()) << envelope.status();
  for (const VendorSettings& vs :
       {VendorSettings{51200, 2394, 67435, 1, 0}, VendorSettings{19200, 3000, 299880, 1, 0}}) {
    const auto built = PredictVendorCycle(stage, EnvelopeOptions{}, vs);
    const auto prebuilt = PredictVendorCycle(stage, *envelope, vs);
    ASSERT_TRUE(built.ok() && prebuilt.ok());
    EXPECT_EQ(built->predicted_cycle_hz, prebuilt->predicted_cycle_hz);
    EXPECT_EQ(built->predicted_cycle_hz_low, prebuilt->predicted_cycle_hz_low);
    EXPECT_EQ(built->move_time_s, prebuilt->move_time_s);
  }
  for (const VendorSettings& bad :
       {VendorSettings{0, 3000, 299880, 1, 0}, VendorSettings{51200 * 100, 3000, 299880, 1, 0}}) {
    const absl::Status built = PredictVendorCycle(stage, EnvelopeOptions{}, bad).status();
    const absl::Status prebuilt = PredictVendorCycle(stage, *envelope, bad).status();
    EXPECT_EQ(built.code(), prebuilt.code());
    EXPECT_EQ(built.message(), prebuilt.message());
    EXPECT_EQ(base::FieldErrorOf(prebuilt)->path, "vendor_settings.distance_counts");
  }
}

TEST(VendorPrediction, FeasibleSettingsRunTheCommandedTrapezoid) {
  // 1000 rpm and 20,000 rpm/s are far inside the envelope: no lag.
  const StageModel stage = ReferenceStage();
  VendorSettings vs{51200, 1000, 20000, 0, 0};
  vs.timing.per_move_overhead_ms = 0.0;  // the profile alone
  const auto p = PredictVendorCycle(stage, EnvelopeOptions{}, vs);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_FALSE(p->envelope_limits_acceleration);
  EXPECT_TRUE(NearRelative(p->move_time_s, p->commanded_move_time_s, 1e-12));
  // 8 revolutions: cruise 1000 rpm, ramps of 50 ms: t = 8/(1000/60) + 0.05 = 0.53 s.
  EXPECT_TRUE(NearRelative(p->move_time_s, 8.0 / (1000.0 / 60.0) + 0.05, 1e-12));
  EXPECT_EQ(p->binding.limit, Limit::kVelocityLimit);
  EXPECT_TRUE(NearRelative(p->predicted_cycle_hz, 1.0 / (2 * p->move_time_s), 1e-12));
}

TEST(VendorPrediction, ReferenceSettingsLagTheCommand) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  for (int64_t counts : {19200, 51200, 128000}) {
    const VendorSettings vs{counts, 3000, 299880, 1, 0};
    const auto p = PredictVendorCycle(stage, EnvelopeOptions{}, vs);
    ASSERT_TRUE(p.ok());
    EXPECT_TRUE(p->envelope_limits_acceleration);
    EXPECT_GT(p->move_time_s, p->commanded_move_time_s) << counts;
    const double stroke_rad = CountsToStroke(stage, counts) / stage.MetresPerRadian();
    const double ref = ReferenceVendorMoveTime(*env, stroke_rad, vs, 1e-6);
    // Tolerance: the reference's linear interpolation of its braking table is
    // O(dt) ~ 1e-6 s on a move of 10-100 ms.
    EXPECT_TRUE(NearRelative(p->move_time_s, ref, 1e-4)) << counts;
    // Dwell and the move-done delay add per move, twice per cycle.
    VendorSettings slower = vs;
    slower.move_done_delay_ms = 5;
    const auto q = PredictVendorCycle(stage, EnvelopeOptions{}, slower);
    ASSERT_TRUE(q.ok());
    EXPECT_TRUE(NearRelative(1.0 / q->predicted_cycle_hz - 1.0 / p->predicted_cycle_hz, 0.010,
                             1e-9));
  }
}

}  // namespace
}  // namespace shuttle::planner
