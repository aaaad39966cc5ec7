// Settings for a target rate (rate_settings.h), the sampled vendor cycle and
// following error (vendor_cycle.h) and the duty search (duty.h), checked
// against brute force and a fixed-step integration, not against their own
// formulas.
#include "shuttle/planner/rate_settings.h"

#include <cmath>
#include <random>

#include "absl/strings/match.h"
#include "gtest/gtest.h"
#include "shuttle/planner/duty.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"
#include "shuttle/planner/vendor_cycle.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

TorqueEnvelope EnvelopeOf(const StageModel& stage) {
  return *TorqueEnvelope::Create(stage, PlannerOptions().envelope);
}

double AngleOf(const StageModel& stage, double stroke_m) {
  return CountsToStroke(stage, StrokeToCounts(stage, stroke_m)) / stage.MetresPerRadian();
}

RateSettingsRequest Request(double stroke_m, double cycle_hz) {
  RateSettingsRequest r;
  r.stroke_m = stroke_m;
  r.cycle_hz = cycle_hz;
  return r;
}

TEST(RateSettings, KeepTheRateOfTheReferenceCaseInWholeUnits) {
  const StageModel stage = ReferenceStage();
  const TorqueEnvelope env = EnvelopeOf(stage);
  const absl::StatusOr<RateSettings> s = PlanSettingsForRate(stage, env, Request(0.04, 2.0));
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->settings.distance_counts, StrokeToCounts(stage, 0.04));
  EXPECT_EQ(s->settings.vel_limit_rpm, std::floor(s->settings.vel_limit_rpm));
  EXPECT_EQ(s->settings.acc_limit_rpm_s, std::floor(s->settings.acc_limit_rpm_s));
  EXPECT_LE(s->settings.vel_limit_rpm, stage.motor.max_speed_rpm);
  EXPECT_LE(std::abs(s->rate_error), kRateTolerance);
  // Its prediction is that of the settings as they are returned.
  const VendorPrediction again = PredictVendorCycle(env, AngleOf(stage, 0.04), s->settings);
  EXPECT_DOUBLE_EQ(again.predicted_cycle_hz, s->prediction.predicted_cycle_hz);
  EXPECT_EQ(s->followable, CheckFollowable(env, s->settings).followable);
  EXPECT_TRUE(s->followable);
}

// No followable settings on a grid of velocity limits keep the rate with a
// lower acceleration limit than the chosen ones (the chosen may be up to a
// grid step and the tolerance above the grid's best).
TEST(RateSettings, AreTheGentlestFollowableOnesThatKeepTheRate) {
  const StageModel stage = ReferenceStage();
  const TorqueEnvelope env = EnvelopeOf(stage);
  const double angle = AngleOf(stage, 0.04);
  FeasibleSettingsRequest f;
  f.stroke_m = 0.04;
  const absl::StatusOr<FeasibleSettings> fastest = PlanFeasibleSettings(stage, f);
  ASSERT_TRUE(fastest.ok());
  for (const double share : {0.3, 0.6, 0.8, 0.95}) {
    // Rates the fastest followable settings reach, so followable ones exist.
    const double rate_hz = share * fastest->prediction.predicted_cycle_hz;
    const absl::StatusOr<RateSettings> chosen =
        PlanSettingsForRate(stage, env, Request(0.04, rate_hz));
    ASSERT_TRUE(chosen.ok()) << rate_hz << " Hz: " << chosen.status();
    ASSERT_TRUE(chosen->followable) << rate_hz;
    // The brute force must reach the chosen settings' own rate, not less.
    const double target_hz = chosen->prediction.predicted_cycle_hz;
    double best_acc = INFINITY;
    for (int i = 1; i <= 200; ++i) {
      VendorSettings s = chosen->settings;
      s.vel_limit_rpm = stage.motor.max_speed_rpm * i / 200.0;
      // The lowest acceleration that reaches the rate at this velocity limit.
      double lo = 1.0, hi = 1e7;
      s.acc_limit_rpm_s = hi;
      if (PredictVendorCycle(env, angle, s).predicted_cycle_hz < target_hz) continue;
      for (int k = 0; k < 60; ++k) {
        s.acc_limit_rpm_s = std::sqrt(lo * hi);
        (PredictVendorCycle(env, angle, s).predicted_cycle_hz >= target_hz ? hi : lo) =
            s.acc_limit_rpm_s;
      }
      s.acc_limit_rpm_s = hi;
      if (CheckFollowable(env, s).followable) best_acc = std::min(best_acc, hi);
    }
    ASSERT_TRUE(std::isfinite(best_acc)) << rate_hz;
    EXPECT_LE(chosen->settings.acc_limit_rpm_s, best_acc * 1.01)
        << rate_hz << " Hz: chosen " << chosen->settings.acc_limit_rpm_s << " rpm/s at "
        << chosen->settings.vel_limit_rpm << " rpm";
  }
}

TEST(RateSettings, RefuseARateBeyondReachAndOneTooSlowToCommand) {
  const StageModel stage = ReferenceStage();
  const TorqueEnvelope env = EnvelopeOf(stage);
  absl::StatusOr<RateSettings> s = PlanSettingsForRate(stage, env, Request(0.04, 20.0));
  ASSERT_EQ(s.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(s.status().message().rfind("cycle_hz = 20", 0), 0u) << s.status();
  // 0.05 Hz at 1 mm: slower than whole rpm and rpm/s can command a move;
  // the dwell makes up the time.
  s = PlanSettingsForRate(stage, env, Request(0.001, 0.05));
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_LE(std::abs(s->rate_error), kRateTolerance);
  EXPECT_GT(s->settings.dwell_ms, kDefaultDwellMs);
  EXPECT_EQ(s->settings.dwell_ms, std::round(s->settings.dwell_ms));
  // 1 mHz at 1 mm would need more than the longest dwell: refused, not an
  // answer that Execute would refuse.
  s = PlanSettingsForRate(stage, env, Request(0.001, 0.001));
  EXPECT_EQ(s.status().code(), absl::StatusCode::kOutOfRange) << s.status();
  EXPECT_TRUE(absl::StrContains(s.status().message(), "longest dwell")) << s.status();
  EXPECT_EQ(PlanSettingsForRate(stage, env, Request(-1.0, 2.0)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// Random stages, strokes and rates below the stroke's max-rate prediction:
// the settings keep the rate, in whole units, within the motor's speed.
TEST(RateSettingsProperty, KeepRatesBelowTheMaxOnRandomStages) {
  std::mt19937_64 rng(testing::Properties().seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int c = 0; c < testing::Properties().cases; ++c) {
    const StageModel stage = testing::RandomStage(rng);
    const double stroke_m = 0.002 + 0.1 * unit(rng);
    const double share = 0.2 + 0.7 * unit(rng);
    const absl::StatusOr<ServoPlan> max = PlanMaxRate(stage, {stroke_m, ServoOptions()});
    if (!max.ok()) continue;
    const absl::StatusOr<TorqueEnvelope> env =
        TorqueEnvelope::Create(stage, PlannerOptions().envelope);
    ASSERT_TRUE(env.ok());
    const double rate_hz = share * max->prediction.predicted_cycle_hz;
    const absl::StatusOr<RateSettings> s =
        PlanSettingsForRate(stage, *env, Request(stroke_m, rate_hz));
    ASSERT_TRUE(s.ok()) << "case " << c << ": " << s.status() << "\n stroke " << stroke_m << " m, "
                        << rate_hz << " Hz on\n"
                        << testing::StageToCode(stage);
    // What a drive would be given: valid settings whose own prediction
    // (made again here, from the settings alone) keeps the rate.
    EXPECT_TRUE(s->settings.Validate(stage.motor).ok())
        << "case " << c << ": " << s->settings.Validate(stage.motor);
    const VendorPrediction again = PredictVendorCycle(*env, AngleOf(stage, stroke_m), s->settings);
    EXPECT_LE(std::abs(again.predicted_cycle_hz / rate_hz - 1.0), kRateTolerance) << "case " << c;
    ++checked;
  }
  EXPECT_GT(checked, testing::Properties().cases / 2);
}

// The sampled cycle against a fixed-step integration of its own
// acceleration, and its torque inside the motor's envelope at every sample.
TEST(VendorCycle, IntegratesToItsPositionsAndStaysInTheEnvelope) {
  const StageModel stage = ReferenceStage();
  const TorqueEnvelope env = EnvelopeOf(stage);
  const double angle = AngleOf(stage, 0.04);
  const absl::StatusOr<ServoPlan> max = PlanMaxRate(stage, {0.04, ServoOptions()});
  ASSERT_TRUE(max.ok());
  const absl::StatusOr<RateSettings> gentle = PlanSettingsForRate(stage, env, Request(0.04, 1.5));
  ASSERT_TRUE(gentle.ok());
  for (const auto& [settings, prediction] : {std::pair{max->vendor_settings, max->prediction},
                                             std::pair{gentle->settings, gentle->prediction}}) {
    const int n = 20000;
    const SampledTrajectory c =
        SampleVendorCycle(env, stage.MetresPerRadian(), angle, settings, prediction, n);
    EXPECT_NEAR(c.time_s[n], 1.0 / prediction.predicted_cycle_hz, 1e-12);
    EXPECT_NEAR(c.position_m.maxCoeff(), 0.04, 1e-6);
    EXPECT_NEAR(c.position_m[n], 0.0, 1e-12);
    double v = 0.0, x = 0.0, worst_v = 0.0, worst_x = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double dt = c.time_s[k] - c.time_s[k - 1];
      const double v_next = v + 0.5 * dt * (c.acceleration_m_s2[k - 1] + c.acceleration_m_s2[k]);
      x += 0.5 * dt * (c.velocity_m_s[k - 1] + c.velocity_m_s[k]);
      v = v_next;
      worst_v = std::max(worst_v, std::abs(v - c.velocity_m_s[k]));
      worst_x = std::max(worst_x, std::abs(x - c.position_m[k]));
    }
    const double v_peak = c.velocity_m_s.abs().maxCoeff();
    EXPECT_LT(worst_v, 0.01 * v_peak) << "velocity against its integrated acceleration";
    EXPECT_LT(worst_x, 1e-4 * 0.04) << "position against its integrated velocity";
    for (int k = 0; k <= n; ++k) {
      const double w = std::abs(RpmToRadPerS(c.speed_rpm[k]));
      ASSERT_LE(std::abs(c.motor_torque_n_m[k]), env.MotorTorque(w) * (1.0 + 1e-9) + 1e-12)
          << "sample " << k << " at " << c.speed_rpm[k] << " rpm";
    }
  }
}

TEST(VendorCycle, FollowingErrorIsZeroWhenFollowedAndGrowsWithTheCommand) {
  const StageModel stage = ReferenceStage();
  const TorqueEnvelope env = EnvelopeOf(stage);
  const double angle = AngleOf(stage, 0.04);
  const absl::StatusOr<ServoPlan> max = PlanMaxRate(stage, {0.04, ServoOptions()});
  ASSERT_TRUE(max.ok());
  FeasibleSettingsRequest f;
  f.stroke_m = 0.04;
  const absl::StatusOr<FeasibleSettings> feasible = PlanFeasibleSettings(stage, f);
  ASSERT_TRUE(feasible.ok());
  EXPECT_NEAR(MaxFollowingErrorRad(env, angle, feasible->settings, feasible->prediction), 0.0,
              1e-6 * angle);
  const double lag = MaxFollowingErrorRad(env, angle, max->vendor_settings, max->prediction);
  EXPECT_GT(lag, 0.0);
  VendorSettings harder = max->vendor_settings;
  harder.acc_limit_rpm_s *= 2.0;
  const VendorPrediction p = PredictVendorCycle(env, angle, harder);
  EXPECT_GT(MaxFollowingErrorRad(env, angle, harder, p), lag);
}

TEST(Duty, TheContinuousRateHoldsAndOnePercentMoreDoesNot) {
  const StageModel stage = ReferenceStage();
  const TorqueEnvelope env = EnvelopeOf(stage);
  const absl::StatusOr<ServoPlan> max = PlanMaxRate(stage, {0.04, ServoOptions()});
  ASSERT_TRUE(max.ok());
  DutyRequest d;
  d.settings = Request(0.04, max->prediction.predicted_cycle_hz);
  const absl::StatusOr<DutyPlan> held = PlanForDuty(stage, env, d);
  ASSERT_TRUE(held.ok()) << held.status();
  EXPECT_FALSE(held->at_ceiling);
  EXPECT_TRUE(held->thermal.continuous);
  DutyRequest faster = d;
  faster.settings.cycle_hz = 1.01 * held->settings.prediction.predicted_cycle_hz;
  const absl::StatusOr<DutyPlan> over = PlanForDuty(stage, env, faster);
  ASSERT_TRUE(over.ok());
  EXPECT_FALSE(over->at_ceiling);  // the faster rate itself does not hold
  EXPECT_LT(over->settings.prediction.predicted_cycle_hz, faster.settings.cycle_hz * 0.999);

  d.duration_s = 0.0;
  EXPECT_EQ(PlanForDuty(stage, env, d).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(RoundForDrive, RoundsDownToWholeUnitsWithinTheSpeedLimit) {
  const StageModel stage = ReferenceStage();
  VendorSettings s;
  s.distance_counts = 100;
  s.vel_limit_rpm = 2999.9999999999995;  // a unit conversion's 3000
  s.acc_limit_rpm_s = 299852.97;
  VendorSettings r = RoundForDrive(s, stage.motor);
  EXPECT_EQ(r.vel_limit_rpm, 3000.0);
  EXPECT_EQ(r.acc_limit_rpm_s, 299852.0);
  s.vel_limit_rpm = 0.2;
  s.acc_limit_rpm_s = 0.3;
  r = RoundForDrive(s, stage.motor);
  EXPECT_EQ(r.vel_limit_rpm, 1.0);
  EXPECT_EQ(r.acc_limit_rpm_s, 1.0);
  s.vel_limit_rpm = 4000.0;
  EXPECT_EQ(RoundForDrive(s, stage.motor).vel_limit_rpm, stage.motor.max_speed_rpm);
}

}  // namespace
}  // namespace shuttle::planner
