// Settings for every reachable rate (issue 25, item 1), as a seeded
// randomized property over random stages and motors, through the Plan use
// case (RunPlan) as the server answers it:
//  - the stated max: a max-rate Plan's recommendation at a random stroke;
//  - every fixed rate below it gets settings whose prediction keeps the
//    rate, whose lag stays within the tracking-limit share, and whose rate
//    an independent fixed-step integration of the move (the reference
//    integrator, not the planner's closed forms) confirms;
//  - just inside the max is planned; 5 % past it is refused with that same
//    max as "at most ... Hz at that stroke".
// Each case prints its stage as C++ and its stroke and rate on failure;
// --cases and --seed come from argv (tests/planner/property_main.cc):
// 200 cases in the test command, --cases=5000 by hand.
#include <cmath>
#include <iostream>
#include <random>
#include <variant>
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/programmable.h"
#include "shuttle/planner/rate_settings.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/server/plan/plan.h"
#include "shuttle/server/plan/rate_out_of_reach.h"
#include "shuttle/server/plan/recommendation.h"
#include "shuttle/testing/reference_integrator.h"
#include "test_support.h"

namespace shuttle::server {
namespace {

using planner::testing::Properties;
using planner::testing::RandomStage;
using planner::testing::StageToCode;

absl::StatusOr<PlanResult> PlanGoal(const planner::StageModel& stage, const PreparedPlan& prepared,
                                    PlanGoal goal) {
  PlanCall call;
  call.goal = std::move(goal);
  call.detail = PlanDetail::kAnswer;
  call.omit_trajectory = true;
  return RunPlan(stage, prepared, call);
}

FixedRateGoal FixedRate(double stroke_m, double cycle_hz) {
  FixedRateGoal g;
  g.stroke_m = stroke_m;
  g.cycle_hz = cycle_hz;
  return g;  // no profile asked for: the servo's own move
}

// The rate of `r`'s settings with the move time integrated by fixed steps
// (the drive's per-move overhead and the dwell as predicted); 0 when the
// envelope is too stiff for fixed steps in a test.
double ReferenceRateHz(const planner::StageModel& stage, const planner::TorqueEnvelope& env,
                       const Recommendation& r) {
  double stiffest = 0.0;
  for (const auto* pieces : {&env.drive_acceleration(), &env.brake_acceleration()}) {
    for (const planner::AffineSegment& piece : *pieces) {
      stiffest = std::max(stiffest, std::fabs(piece.c1));
    }
  }
  const double move_s = r.prediction.move_time_s;
  const double dt = std::min(move_s / 20000, 0.02 / std::max(stiffest, 1e-300));
  if (move_s / dt > 2e6) return 0.0;
  const double angle =
      planner::CountsToStroke(stage, r.settings.distance_counts) / stage.MetresPerRadian();
  const double reference_move_s = planner::ReferenceVendorMoveTime(env, angle,
                                                                            r.settings, dt);
  // Everything in the half period but the move, as predicted.
  const double rest_s = 0.5 / r.prediction.predicted_cycle_hz - move_s;
  return 0.5 / (reference_move_s + rest_s);
}

TEST(RateSettingsProperty, EveryRateBelowTheStatedMaxGetsSettingsThatKeepIt) {
  std::mt19937_64 rng(Properties().seed ^ 25);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int planned = 0, rates = 0, no_max = 0, stiff = 0, followed = 0;
  for (int i = 0; i < Properties().cases; ++i) {
    const planner::StageModel stage = RandomStage(rng);
    ASSERT_TRUE(stage.Validate().ok()) << stage.Validate() << "\n" << StageToCode(stage);
    const double stroke_m = stage.screw.lead_m * std::exp(std::log(0.05) + u(rng) * std::log(1e3));
    SCOPED_TRACE(::testing::Message() << "case " << i << " of seed " << Properties().seed
                                      << ", stroke_m = " << stroke_m << "; reproducer:\n"
                                      << StageToCode(stage));
    absl::StatusOr<ReportOptions> reports = ReportOptionsFor({}, &stage.motor);
    ASSERT_TRUE(reports.ok()) << reports.status();
    const PreparedPlan prepared = PreparePlan(stage, planner::ServoOptions{}, *reports);
    ASSERT_TRUE(prepared.envelope.ok()) << prepared.envelope.status();
    absl::StatusOr<PlanResult> max = PlanGoal(stage, prepared, MaxRateGoal{stroke_m, {}});
    if (!max.ok()) {  // a stroke past the travel, or a max past the planner's bounds
      ASSERT_EQ(max.status().code(), absl::StatusCode::kInvalidArgument) << max.status();
      ++no_max;
      continue;
    }
    ASSERT_TRUE(max->recommendation.has_value());
    const double max_hz = max->recommendation->prediction.predicted_cycle_hz;
    if (!(max_hz >= 10.0 * planner::kMinCycleHz && max_hz <= planner::kMaxCycleHz)) {
      ++no_max;
      continue;
    }
    ++planned;
    std::vector<double> shares = {0.999};
    for (int k = 0; k < 3; ++k) shares.push_back(std::exp(std::log(0.1) + u(rng) * -std::log(0.1)));
    for (const double share : shares) {
      const double rate_hz = share * max_hz;
      SCOPED_TRACE(::testing::Message() << "cycle_hz = " << rate_hz << " (" << share
                                        << " of the stated max " << max_hz << " Hz)");
      absl::StatusOr<PlanResult> fixed = PlanGoal(stage, prepared, FixedRate(stroke_m, rate_hz));
      ASSERT_TRUE(fixed.ok()) << fixed.status();
      ASSERT_TRUE(fixed->recommendation.has_value());
      const Recommendation& r = *fixed->recommendation;
      ++rates;
      EXPECT_LE(std::abs(r.prediction.predicted_cycle_hz / rate_hz - 1.0), planner::kRateTolerance)
          << r.prediction.predicted_cycle_hz;
      EXPECT_EQ(r.settings.distance_counts, planner::StrokeToCounts(stage, stroke_m));
      EXPECT_EQ(r.stroke_shortfall_m, 0.0);
      const double lag = planner::LagCounts(stage, *prepared.envelope, r.settings, r.prediction);
      EXPECT_LE(lag, kTrackingLimitShare * reports->tracking_limit_counts);
      if (r.followable) ++followed;
      // Re-predicted from scratch (a new envelope) and re-integrated.
      absl::StatusOr<planner::VendorPrediction> again =
          planner::PredictVendorCycle(stage, planner::EnvelopeOptions{}, r.settings);
      ASSERT_TRUE(again.ok()) << again.status();
      EXPECT_LE(std::abs(again->predicted_cycle_hz / rate_hz - 1.0), planner::kRateTolerance);
      const double reference_hz = ReferenceRateHz(stage, *prepared.envelope, r);
      if (reference_hz == 0.0) {
        ++stiff;
      } else {
        EXPECT_LE(std::abs(reference_hz / rate_hz - 1.0), planner::kRateTolerance + 1e-4)
            << "fixed steps give " << reference_hz << " Hz";
      }
      if (::testing::Test::HasFailure()) return;
    }
    // Past the max: refused, stating that same max, itself planned above.
    absl::StatusOr<PlanResult> past = PlanGoal(stage, prepared, FixedRate(stroke_m, 1.05 * max_hz));
    if (1.05 * max_hz <= planner::kMaxCycleHz) {
      ASSERT_FALSE(past.ok()) << "1.05 x the max planned at "
                              << past->recommendation->prediction.predicted_cycle_hz << " Hz";
      ASSERT_EQ(past.status().code(), absl::StatusCode::kOutOfRange) << past.status();
      const std::optional<RateOutOfReach> reach = RateOutOfReachOf(past.status());
      ASSERT_TRUE(reach.has_value()) << past.status();
      EXPECT_NEAR(reach->max_cycle_hz_at_stroke, max_hz, 1e-9 * max_hz) << past.status();
    }
    if (::testing::Test::HasFailure()) return;
  }
  std::cout << "rate settings: " << planned << " stages planned (" << no_max
            << " strokes without a max in bounds), " << rates << " rates kept (" << followed
            << " of them by followable settings, the rest lagging within the limit), " << stiff << " too stiff to re-integrate\n";
  EXPECT_GE(planned, Properties().cases / 2);
  EXPECT_LE(stiff, rates / 5);
}

}  // namespace
}  // namespace shuttle::server
