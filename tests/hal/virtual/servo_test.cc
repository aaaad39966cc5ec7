// The position servo: gains from the bandwidth and I_eff, the feedforward,
// the braking curve joining the linear region smoothly, the speed limit.
#include "shuttle/hal/virtual/servo.h"

#include <cmath>

#include "gtest/gtest.h"
#include "shuttle/planner/units.h"

namespace shuttle::hal::virtual_stage {
namespace {

ServoPlantModel Model() {
  ServoPlantModel m;
  m.inertia_kg_m2 = 2e-4;
  m.coulomb_n_m = 0.0;
  m.viscous_n_m_s_per_rad = 0.01;
  m.speed_limit_rad_s = 300.0;
  return m;
}

TEST(PositionServo, GainsComeFromTheBandwidth) {
  const PositionServo servo(Model(), 100.0);
  const double wn = planner::kTwoPi * 100.0;
  EXPECT_NEAR(servo.speed_gain_per_s(), 2.0 * wn, 1e-9);
  EXPECT_NEAR(servo.position_gain_per_s2(), wn * wn, 1e-6);
}

TEST(PositionServo, FeedsAccelerationAndFrictionForward) {
  const PositionServo servo(Model(), 100.0);
  // On the command: I a + b w.
  EXPECT_NEAR(servo.Torque(1.0, 50.0, 1000.0, 1.0, 50.0), 2e-4 * 1000.0 + 0.01 * 50.0, 1e-12);
}

TEST(PositionServo, LinearPdNearTheCommand) {
  const PositionServo servo(Model(), 100.0);
  const double wn = planner::kTwoPi * 100.0;
  const double e = 1e-3;
  const double tau = servo.Torque(e, 0.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(tau, 2e-4 * wn * wn * e + 0.01 * (wn / 2.0) * e, 1e-9);
}

TEST(PositionServo, BrakingCurveJoinsTheLinearRegionContinuously) {
  PositionServo servo(Model(), 100.0);
  const double decel = 20000.0;
  servo.SetCatchUpDeceleration(decel);
  const double kv = servo.speed_gain_per_s();
  const double edge = 8.0 * decel / (kv * kv);
  const double below = servo.Torque(edge * (1.0 - 1e-7), 0.0, 0.0, 0.0, 0.0);
  const double above = servo.Torque(edge * (1.0 + 1e-7), 0.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(below, above, 1e-5 * std::fabs(below));
  // Far away it asks for the braking-curve speed sqrt(2 a e) - 2 a / k_v.
  const double e = 1.0;
  const double speed = std::sqrt(2.0 * decel * e) - 2.0 * decel / kv;
  EXPECT_NEAR(servo.Torque(e, 0.0, 0.0, 0.0, 0.0), 2e-4 * kv * speed + 0.01 * speed, 1e-9);
  EXPECT_NEAR(servo.Torque(-e, 0.0, 0.0, 0.0, 0.0), -(2e-4 * kv * speed + 0.01 * speed), 1e-9);
}

TEST(PositionServo, SpeedDemandStaysWithinTheSpeedLimit) {
  const PositionServo servo(Model(), 100.0);
  // Far behind a command at the limit, already at the limit: only friction,
  // and no acceleration feedforward.
  EXPECT_NEAR(servo.Torque(10.0, 300.0, 5000.0, 0.0, 300.0), 0.01 * 300.0, 1e-9);
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage
