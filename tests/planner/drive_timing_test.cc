// The drive's per-move timing (drive_timing.h): the closed-form overhead
// against a fixed-step reference of the same model, the band, validation.
#include "shuttle/planner/drive_timing.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/testing/readme_figures.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/testing/reference_integrator.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

VendorSettings Settings(int64_t counts, double vel_rpm, double acc_rpm_s) {
  VendorSettings s;
  s.distance_counts = counts;
  s.vel_limit_rpm = vel_rpm;
  s.acc_limit_rpm_s = acc_rpm_s;
  s.dwell_ms = 1.0;
  return s;
}

// Every combination of a lagging (reference) and a followed (gentle)
// command, RAS off to the top of the band, verify time and window.
TEST(DriveTiming, OverheadMatchesTheFixedStepReference) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  for (const int64_t counts : {19200, 51200, 128000}) {
    for (const auto& [vel, acc] : {std::pair{3000.0, 299880.0}, std::pair{1000.0, 20000.0}}) {
      for (const double ras : {0.0, 3.0, 10.0}) {
        for (const double verify : {0.0, 10.0}) {
          for (const double window : {1.0, 10.0, 200.0}) {
            VendorSettings vs = Settings(counts, vel, acc);
            vs.move_done_delay_ms = 2.0;
            vs.timing.ras_delay_ms = ras;
            vs.timing.move_done_verify_ms = verify;
            vs.timing.in_range_window_counts = window;
            const double stroke_rad = CountsToStroke(stage, counts) / stage.MetresPerRadian();
            const VendorPrediction p = PredictVendorCycle(*env, stroke_rad, vs);
            const double ref_ms =
                1e3 * ReferenceVendorOverhead(*env, stroke_rad, vs, p.timing, 1e-6);
            // Tolerance: the reference's step (1 us) and its tracked move time
            // (relative 1e-4 of 10-100 ms, vendor_test) bound the difference.
            EXPECT_NEAR(p.per_move_overhead_ms, ref_ms, 0.02)
                << counts << " counts, " << vel << " rpm, RAS " << ras << ", verify " << verify
                << ", window " << window;
            // Never less than the verify time and the extra delay: no
            // prediction above what the tracked move allows.
            EXPECT_GE(p.per_move_overhead_ms, verify + 2.0 - 1e-9);
          }
        }
      }
    }
  }
}

TEST(DriveTiming, FollowedCommandAddsTheRasDelayAndTheVerifyTime) {
  const StageModel stage = ReferenceStage();
  VendorSettings vs = Settings(51200, 1000, 20000);
  vs.timing.ras_delay_ms = 5.0;
  vs.timing.move_done_verify_ms = 7.0;
  const auto p = PredictVendorCycle(stage, EnvelopeOptions{}, vs);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_NEAR(p->per_move_overhead_ms, 12.0, 1e-9);
  EXPECT_TRUE(NearRelative(p->predicted_cycle_hz,
                           1.0 / (2.0 * (p->move_time_s + 12e-3 + 1e-3)), 1e-12));
}

TEST(DriveTiming, BandHoldsThePointAndNarrowsToWhatIsGiven) {
  const StageModel stage = ReferenceStage();
  for (const int64_t counts : {19200, 51200, 128000}) {
    const VendorSettings open = Settings(counts, 3000, 299880);
    const auto p = PredictVendorCycle(stage, EnvelopeOptions{}, open);
    ASSERT_TRUE(p.ok());
    // The README's band table prints these (3 decimals, the width whole
    // percent): a figure that drifts fails here.
    const char* const row = counts == 19200 ? "1.5 cm" : counts == 51200 ? "4 cm" : "10 cm";
    const std::vector<double> printed = shuttle::testing::ReadmeTableRow(
        std::string(SHUTTLE_SOURCE_DIR) + "/README.md", "**Band width on the reference stage**",
        row);
    ASSERT_EQ(printed.size(), 4u) << "README band row " << row;
    EXPECT_NEAR(printed[0], p->predicted_cycle_hz_low, 0.0005 + 1e-9) << row;
    EXPECT_NEAR(printed[1], p->predicted_cycle_hz, 0.0005 + 1e-9) << row;
    EXPECT_NEAR(printed[2], p->predicted_cycle_hz_high, 0.0005 + 1e-9) << row;
    EXPECT_NEAR(printed[3],
                100.0 * (p->predicted_cycle_hz_high - p->predicted_cycle_hz_low) /
                    p->predicted_cycle_hz,
                0.5 + 1e-9)
        << row;
    EXPECT_LT(p->predicted_cycle_hz_low, p->predicted_cycle_hz);
    EXPECT_GT(p->predicted_cycle_hz_high, p->predicted_cycle_hz);
    // Even the band's fast end stays below the stroke's time-optimal rate
    // (same dwell): no drive timing makes the motor faster than physics.
    const auto env = TorqueEnvelope::Create(stage, {});
    ASSERT_TRUE(env.ok());
    const double angle = CountsToStroke(stage, counts) / stage.MetresPerRadian();
    EXPECT_LE(p->predicted_cycle_hz_high,
              CycleHzOf(SolveTimeOptimalMove(*env, angle).move_time_s, 0.0, 1e-3 * open.dwell_ms));
    // The fast end: no RAS, no verify; the slow end: 10 ms and 20 ms.
    VendorSettings fast = open, slow = open;
    fast.timing.ras_delay_ms = kRasDelayBandLowMs;
    fast.timing.move_done_verify_ms = kMoveDoneVerifyBandLowMs;
    slow.timing.ras_delay_ms = kRasDelayBandHighMs;
    slow.timing.move_done_verify_ms = kMoveDoneVerifyBandHighMs;
    EXPECT_DOUBLE_EQ(PredictVendorCycle(stage, EnvelopeOptions{}, fast)->predicted_cycle_hz,
                     p->predicted_cycle_hz_high);
    EXPECT_DOUBLE_EQ(PredictVendorCycle(stage, EnvelopeOptions{}, slow)->predicted_cycle_hz,
                     p->predicted_cycle_hz_low);
    std::printf("%6lld counts: band %.4f .. %.4f Hz around %.4f Hz (%.1f %% wide), overhead %.2f ms\n",
                static_cast<long long>(counts), p->predicted_cycle_hz_low,
                p->predicted_cycle_hz_high, p->predicted_cycle_hz,
                100.0 * (p->predicted_cycle_hz_high - p->predicted_cycle_hz_low) /
                    p->predicted_cycle_hz,
                p->per_move_overhead_ms);
    // Given values narrow it: both given, a point.
    VendorSettings given = open;
    given.timing.ras_delay_ms = 4.0;
    given.timing.move_done_verify_ms = 12.0;
    const auto g = PredictVendorCycle(stage, EnvelopeOptions{}, given);
    ASSERT_TRUE(g.ok());
    EXPECT_DOUBLE_EQ(g->predicted_cycle_hz_low, g->predicted_cycle_hz);
    EXPECT_DOUBLE_EQ(g->predicted_cycle_hz_high, g->predicted_cycle_hz);
    // One given: narrower than none.
    VendorSettings one = open;
    one.timing.ras_delay_ms = 3.0;
    const auto o = PredictVendorCycle(stage, EnvelopeOptions{}, one);
    EXPECT_GT(o->predicted_cycle_hz_low, p->predicted_cycle_hz_low);
    EXPECT_LT(o->predicted_cycle_hz_high, p->predicted_cycle_hz_high);
  }
}

TEST(DriveTiming, AGivenOverheadReplacesTheModel) {
  const StageModel stage = ReferenceStage();
  VendorSettings vs = Settings(51200, 3000, 299880);
  vs.timing.per_move_overhead_ms = 6.5;
  vs.timing.ras_delay_ms = 40.0;  // ignored: the overhead is given as a whole
  const auto p = PredictVendorCycle(stage, EnvelopeOptions{}, vs);
  ASSERT_TRUE(p.ok());
  EXPECT_TRUE(p->overhead_given);
  EXPECT_DOUBLE_EQ(p->per_move_overhead_ms, 6.5);
  EXPECT_TRUE(NearRelative(p->predicted_cycle_hz,
                           1.0 / (2.0 * (p->move_time_s + 6.5e-3 + 1e-3)), 1e-12));
  EXPECT_DOUBLE_EQ(p->predicted_cycle_hz_low, p->predicted_cycle_hz);
  EXPECT_DOUBLE_EQ(p->predicted_cycle_hz_high, p->predicted_cycle_hz);
}

TEST(DriveTiming, OutOfRangeValuesNameTheField) {
  const MotorModel motor = ReferenceStage().motor;
  struct Case {
    const char* field;
    DriveTimingSettings timing;
  };
  DriveTimingSettings ras, verify, window, overhead, nan;
  ras.ras_delay_ms = 61.0;
  verify.move_done_verify_ms = -1.0;
  window.in_range_window_counts = 0.5;
  overhead.per_move_overhead_ms = 1e9;
  nan.ras_delay_ms = std::nan("");
  for (const Case& c :
       {Case{"timing.ras_delay_ms", ras}, Case{"timing.move_done_verify_ms", verify},
        Case{"timing.in_range_window_counts", window},
        Case{"timing.per_move_overhead_ms", overhead}, Case{"timing.ras_delay_ms", nan}}) {
    VendorSettings vs = Settings(51200, 3000, 299880);
    vs.timing = c.timing;
    const absl::Status s = vs.Validate(motor);
    EXPECT_TRUE(absl::IsInvalidArgument(s)) << c.field;
    EXPECT_EQ(s.message().substr(0, std::string(c.field).size()), c.field) << s.message();
    // VendorSettings names its own member; the server maps it to the wire.
    EXPECT_EQ(base::FieldErrorOf(s)->path, c.field) << s.message();
  }
}

}  // namespace
}  // namespace shuttle::planner
