// Followable vendor settings: hand-computed optima, the reference strokes,
// and the followability check of given settings.
#include "shuttle/planner/feasible_settings.h"

#include <cmath>
#include <iostream>

#include "absl/strings/str_format.h"
#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/units.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

// On an affine piece of drive torque c0 + c1 w (c1 < 0), the trapezoid time
// theta / v + I v / (c0 + c1 v) is least where
// sqrt(theta) (c0 + c1 v) = sqrt(I c0) v, i.e. v = sqrt(theta) c0 / (sqrt(I c0) - c1 sqrt(theta)).
double StationaryVelocity(double theta, double inertia, double c0, double c1) {
  return std::sqrt(theta) * c0 / (std::sqrt(inertia * c0) - c1 * std::sqrt(theta));
}

TEST(FeasibleSettings, ConstantAccelerationGivesTheTimeOptimalMove) {
  StageModel stage = ReferenceStage();
  stage.motor.peak.points = {{0.0, 1.8}, {100000.0, 1.8}};
  stage.torque_floor_n_m = 0.0;
  for (double stroke : {0.005, 0.04}) {  // a triangle below the cap; a trapezoid at the cap
    FeasibleSettingsRequest request;
    request.round_for_drive = false;  // the exact optimum, before the drive's rounding
    request.stroke_m = stroke;
    request.options.planner.envelope.friction = false;
    request.options.dwell_ms = 0.0;
    const auto fs = PlanFeasibleSettings(stage, request);
    ASSERT_TRUE(fs.ok()) << fs.status();
    const double a = 1.8 / stage.EffectiveInertia();
    EXPECT_TRUE(NearRelative(RpmPerSToRadPerS2(fs->settings.acc_limit_rpm_s), a, 2e-9));
    EXPECT_LT(fs->shortfall, 1e-8) << stroke;
    EXPECT_GE(fs->shortfall, -1e-12) << stroke;
  }
}

TEST(FeasibleSettings, ReferenceOptimaMatchTheStationaryPointOfEachPiece) {
  const StageModel stage = ReferenceStage();
  const double inertia = stage.EffectiveInertia();
  const double tc = stage.CoulombTorque();
  const double b = stage.viscous_damping_n_m_s_per_rad;
  const double r = stage.MetresPerRadian();
  // 2 mm: optimum on the flat part of the curve (below 2000 rpm), drive 5.65 - tc - b w.
  {
    FeasibleSettingsRequest request;
    request.round_for_drive = false;  // the exact optimum, before the drive's rounding
    request.stroke_m = 0.002;
    const auto fs = PlanFeasibleSettings(stage, request);
    ASSERT_TRUE(fs.ok()) << fs.status();
    const double theta = CountsToStroke(stage, fs->settings.distance_counts) / r;
    const double v = StationaryVelocity(theta, inertia, 5.65 - tc, -b);
    ASSERT_LT(v, RpmToRadPerS(2000.0));
    EXPECT_TRUE(NearRelative(RpmToRadPerS(fs->settings.vel_limit_rpm), v, 1e-6));
    EXPECT_TRUE(NearRelative(RpmPerSToRadPerS2(fs->settings.acc_limit_rpm_s),
                             (5.65 - tc - b * v) / inertia, 1e-6));
    EXPECT_TRUE(fs->cruises);
    EXPECT_EQ(fs->binding.limit, Limit::kTorqueEnvelope);
  }
  // 1.5 cm: optimum on the falling part, T_m = 5.65 - 4.75 (w - w_2000) / (w_3000 - w_2000).
  {
    FeasibleSettingsRequest request;
    request.round_for_drive = false;  // the exact optimum, before the drive's rounding
    request.stroke_m = 0.015;
    const auto fs = PlanFeasibleSettings(stage, request);
    ASSERT_TRUE(fs.ok()) << fs.status();
    const double w2 = RpmToRadPerS(2000.0), w3 = RpmToRadPerS(3000.0);
    const double slope = -4.75 / (w3 - w2);
    const double c0 = 5.65 - slope * w2 - tc, c1 = slope - b;
    const double theta = CountsToStroke(stage, fs->settings.distance_counts) / r;
    const double v = StationaryVelocity(theta, inertia, c0, c1);
    ASSERT_GT(v, w2);
    EXPECT_TRUE(NearRelative(RpmToRadPerS(fs->settings.vel_limit_rpm), v, 1e-6));
    EXPECT_TRUE(NearRelative(RpmPerSToRadPerS2(fs->settings.acc_limit_rpm_s),
                             (c0 + c1 * v) / inertia, 1e-6));
  }
}

TEST(FeasibleSettings, ReferenceStrokesAreFollowedExactly) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  std::cout << "stroke_cm  vel_rpm  acc_rpm_s  f_feasible_hz  f_opt_same_dwell_hz  shortfall_%  "
               "f_paper_settings_predicted_hz  binding\n";
  for (double cm : {1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 7.5, 10.0}) {
    FeasibleSettingsRequest request;
    request.round_for_drive = false;  // the exact optimum, before the drive's rounding
    request.stroke_m = cm / 100.0;  // default dwell 1 ms, as on the reference hardware
    const auto fs = PlanFeasibleSettings(stage, request);
    ASSERT_TRUE(fs.ok()) << fs.status();
    // The prediction (which integrates min(a_cmd, envelope)) is the command
    // itself, plus the drive's RAS delay and verify time per move (followed:
    // no lag, so the window adds nothing).
    EXPECT_TRUE(NearRelative(fs->prediction.move_time_s, fs->move_time_s, 1e-9)) << cm;
    const double drive_s = 1e-3 * (kDefaultRasDelayMs + kDefaultMoveDoneVerifyMs);
    EXPECT_TRUE(NearRelative(fs->prediction.predicted_cycle_hz,
                             1.0 / (1.0 / fs->cycle_hz + 2.0 * drive_s), 1e-9))
        << cm;
    const Followability f = CheckFollowable(*env, fs->settings);
    EXPECT_TRUE(f.followable) << cm << ": " << f.binding.detail;
    EXPECT_GE(f.acceleration_margin_rpm_s, 0.0);
    EXPECT_GT(fs->shortfall, 0.0) << cm;
    EXPECT_LT(fs->shortfall, 0.5) << cm;
    // The paper's settings (3000 rpm, 299,880 rpm/s) lag the command.
    const VendorSettings paper{fs->settings.distance_counts, 3000, 299880, 1, 0};
    const VendorPrediction lagging = PredictVendorCycle(
        *env, CountsToStroke(stage, paper.distance_counts) / stage.MetresPerRadian(), paper);
    std::cout << absl::StrFormat("%9.1f  %7.1f  %9.0f  %13.4f  %19.4f  %11.2f  %29.4f  %s\n", cm,
                                 fs->settings.vel_limit_rpm, fs->settings.acc_limit_rpm_s,
                                 fs->cycle_hz, fs->time_optimal_cycle_hz, 100 * fs->shortfall,
                                 lagging.predicted_cycle_hz, LimitName(fs->binding.limit));
  }
}

TEST(Followability, ReportsWhereTheCommandOutrunsTheEnvelope) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  const double inertia = env->inertia_kg_m2();
  const double tc = env->coulomb_n_m();

  // Far inside: 1000 rpm, 20,000 rpm/s.
  Followability f = CheckFollowable(*env, {51200, 1000, 20000, 0, 0});
  EXPECT_TRUE(f.followable);
  EXPECT_FALSE(f.braking_fails);
  EXPECT_EQ(f.binding.limit, Limit::kNone);
  const double drive_1000 = (5.65 - tc - 0.01 * RpmToRadPerS(1000)) / inertia;
  EXPECT_TRUE(
      NearRelative(f.acceleration_margin_rpm_s, RadPerS2ToRpmPerS(drive_1000) - 20000.0, 1e-9));

  // Commanding the envelope's value at 2500 rpm up to 3000 rpm: fails from
  // 2500 rpm to the limit. By hand: T_m(2500) = 5.65 - 4.75 / 2 = 3.275 N m.
  const double drive_2500 = (3.275 - tc - 0.01 * RpmToRadPerS(2500)) / inertia;
  f = CheckFollowable(*env, {51200, 3000, RadPerS2ToRpmPerS(drive_2500), 0, 0});
  EXPECT_FALSE(f.followable);
  EXPECT_NEAR(f.first_failing_speed_rpm, 2500.0, 1e-6);
  EXPECT_NEAR(f.failing_until_rpm, 3000.0, 1e-9);
  EXPECT_FALSE(f.braking_fails);
  EXPECT_EQ(f.binding.limit, Limit::kTorqueEnvelope);
  EXPECT_LT(f.acceleration_margin_rpm_s, 0.0);

  // Past the standstill torque: fails from 0; braking too until friction helps
  // enough: 5.65 + tc + 0.01 w = 6 N m at w = (0.35 - tc) / 0.01.
  f = CheckFollowable(*env, {51200, 3000, RadPerS2ToRpmPerS(6.0 / inertia), 0, 0});
  EXPECT_FALSE(f.followable);
  EXPECT_EQ(f.first_failing_speed_rpm, 0.0);
  EXPECT_NEAR(f.failing_until_rpm, 3000.0, 1e-9);
  EXPECT_TRUE(f.braking_fails);
  EXPECT_EQ(f.first_braking_failure_rpm, 0.0);

  // The paper's settings: 299,880 rpm/s is the envelope at standstill, so
  // they outrun it from (nearly) standstill up.
  f = CheckFollowable(*env, {51200, 3000, 299880, 1, 0});
  EXPECT_FALSE(f.followable);
  EXPECT_LT(f.first_failing_speed_rpm, 5.0);
  std::cout << "paper settings: fail from " << f.first_failing_speed_rpm << " to "
            << f.failing_until_rpm << " rpm, margin " << f.acceleration_margin_rpm_s << " rpm/s ("
            << LimitName(f.binding.limit) << ")\n";

  // The validating overload rejects a velocity limit past the motor's.
  const auto bad = CheckFollowable(stage, {}, {51200, 4000, 1000, 0, 0});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(FeasibleSettings, RejectsBadRequests) {
  const StageModel stage = ReferenceStage();
  FeasibleSettingsRequest request;
  request.round_for_drive = false;  // the exact optimum, before the drive's rounding
  request.stroke_m = -1.0;
  EXPECT_EQ(PlanFeasibleSettings(stage, request).status().code(),
            absl::StatusCode::kInvalidArgument);
  request.stroke_m = 0.04;
  request.options.move_done_delay_ms = NAN;
  EXPECT_EQ(PlanFeasibleSettings(stage, request).status().code(),
            absl::StatusCode::kInvalidArgument);
  request.options.move_done_delay_ms = 0.0;
  request.stroke_m = 1e-6;  // rounds to one encoder count (0.78 um)
  EXPECT_TRUE(PlanFeasibleSettings(stage, request).ok());
}

}  // namespace
}  // namespace shuttle::planner
