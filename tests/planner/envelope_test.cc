// The torque envelope against the formulas of METHOD.md §1, point by point.
#include "shuttle/planner/envelope.h"

#include <algorithm>

#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

TEST(Envelope, MatchesTheFormulaAtEverySpeed) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok()) << env.status();
  const double tc = stage.CoulombTorque();
  const double b = stage.viscous_damping_n_m_s_per_rad;
  for (double rpm = 0; rpm <= 3000; rpm += 7.3) {
    const double w = RpmToRadPerS(rpm);
    const double tm = stage.motor.peak.TorqueAt(w);
    const double expected_drive = std::max(tm - (tc + b * w), 0.1);
    EXPECT_NEAR(env->DriveTorque(w), expected_drive, 1e-12) << rpm << " rpm";
    EXPECT_NEAR(env->MotorTorque(w), std::max(tm, tc + b * w + 0.1), 1e-12) << rpm << " rpm";
    EXPECT_NEAR(env->BrakeTorque(w), env->MotorTorque(w) + tc + b * w, 1e-12);
    EXPECT_EQ(env->FloorActive(w), tm - (tc + b * w) < 0.1) << rpm << " rpm";
  }
}

TEST(Envelope, SegmentsAgreeWithPointEvaluation) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  const AffineSegments& drive = env->drive_acceleration();
  ASSERT_FALSE(drive.empty());
  EXPECT_EQ(drive.front().speed_lo, 0.0);
  EXPECT_NEAR(drive.back().speed_hi, env->speed_cap_rad_s(), 1e-12);
  for (size_t i = 0; i < drive.size(); ++i) {
    if (i > 0) {
      EXPECT_EQ(drive[i].speed_lo, drive[i - 1].speed_hi) << "contiguous";
    }
    for (double u : {0.0, 0.3, 0.7, 1.0}) {
      const double w = drive[i].speed_lo + u * (drive[i].speed_hi - drive[i].speed_lo);
      EXPECT_NEAR(drive[i].At(w) * env->inertia_kg_m2(), env->DriveTorque(w), 1e-9);
      EXPECT_NEAR(env->brake_acceleration()[i].At(w) * env->inertia_kg_m2(), env->BrakeTorque(w),
                  1e-9);
    }
  }
}

TEST(Envelope, FloorLetsTheReferenceMotorReachItsCap) {
  // METHOD.md §1: motor torque minus b w reaches zero near 2600 rpm.
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  EXPECT_FALSE(env->FloorActive(RpmToRadPerS(2400)));
  EXPECT_TRUE(env->FloorActive(RpmToRadPerS(2700)));
  EXPECT_DOUBLE_EQ(env->DriveTorque(RpmToRadPerS(2900)), 0.1);
}

TEST(Envelope, WithoutFrictionTheDriveIsTheCurve) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {TorqueLevel::kRated, false});
  ASSERT_TRUE(env.ok());
  EXPECT_EQ(env->coulomb_n_m(), 0.0);
  EXPECT_NEAR(env->DriveTorque(RpmToRadPerS(1000)), 2.1, 1e-12);
  EXPECT_NEAR(env->BrakeTorque(RpmToRadPerS(1000)), 2.1, 1e-12);
}

}  // namespace
}  // namespace shuttle::planner

namespace shuttle::planner {
namespace {

TEST(Envelope, KnowsWhereTheFloorStarts) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  const double w = env->floor_from_rad_s();
  EXPECT_GT(RadPerSToRpm(w), 2400);
  EXPECT_LT(RadPerSToRpm(w), 2800);
  EXPECT_FALSE(env->FloorActive(w * (1 - 1e-9)));
  EXPECT_TRUE(env->FloorActive(w * (1 + 1e-9)));
  StageModel no_floor = stage;
  no_floor.viscous_damping_n_m_s_per_rad = 0.0;
  const auto env2 = TorqueEnvelope::Create(no_floor, {});
  ASSERT_TRUE(env2.ok());
  EXPECT_TRUE(std::isinf(env2->floor_from_rad_s()));
}

}  // namespace
}  // namespace shuttle::planner
