// The mechanics (stick-slip friction, viscous decay, semi-implicit Euler),
// the torque saturation on the envelope, the encoder and the observer.
#include "shuttle/hal/virtual/plant.h"

#include <cmath>

#include "gtest/gtest.h"
#include "shuttle/hal/virtual/encoder.h"
#include "shuttle/hal/virtual/speed_observer.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"

namespace shuttle::hal::virtual_stage {
namespace {

constexpr double kDt = 1e-4;  // [s]

PlantParameters Parameters(double coulomb, double viscous) {
  PlantParameters p;
  p.inertia_kg_m2 = 1.8e-4;
  p.coulomb_n_m = coulomb;
  p.viscous_n_m_s_per_rad = viscous;
  return p;
}

TEST(Plant, StaysAtRestBelowTheStaticFriction) {
  Plant plant(Parameters(0.1, 0.01));
  plant.Reset(1.0);
  for (int i = 0; i < 10000; ++i) plant.Step(0.099, kDt);
  EXPECT_EQ(plant.speed_rad_s(), 0.0);
  EXPECT_EQ(plant.angle_rad(), 1.0);
}

TEST(Plant, BreaksAwayAboveTheStaticFriction) {
  Plant plant(Parameters(0.1, 0.0));
  plant.Reset(0.0);
  for (int i = 0; i < 100; ++i) plant.Step(-0.28, kDt);  // net -0.18 N m
  EXPECT_NEAR(plant.speed_rad_s(), -0.18 / 1.8e-4 * 100 * kDt, 1e-9);
}

TEST(Plant, ViscousDecayHasTheTimeConstantOfInertiaOverDamping) {
  Plant plant(Parameters(0.0, 0.01));
  plant.Reset(0.0);
  // Spin up to 100 rad/s at constant torque, then coast for one time constant.
  while (plant.speed_rad_s() < 100.0) plant.Step(5.0, kDt);
  const double w0 = plant.speed_rad_s();
  const int n = static_cast<int>(std::lround(1.8e-4 / 0.01 / kDt));
  for (int i = 0; i < n; ++i) plant.Step(0.0, kDt);
  EXPECT_NEAR(plant.speed_rad_s() / w0, std::exp(-1.0), 5e-3);
}

TEST(Plant, CoulombStopsTheBodyExactlyAtZeroWithoutChatter) {
  Plant plant(Parameters(0.05, 0.0));
  plant.Reset(0.0);
  for (int i = 0; i < 10; ++i) plant.Step(1.0, kDt);
  ASSERT_GT(plant.speed_rad_s(), 0.0);
  int steps = 0;
  while (plant.speed_rad_s() != 0.0 && steps < 100000) {
    plant.Step(0.0, kDt);
    ++steps;
  }
  EXPECT_EQ(plant.speed_rad_s(), 0.0);
  const double angle = plant.angle_rad();
  for (int i = 0; i < 1000; ++i) plant.Step(0.0, kDt);
  EXPECT_EQ(plant.speed_rad_s(), 0.0);
  EXPECT_EQ(plant.angle_rad(), angle);
}

TEST(Plant, MatchesTheExactSolutionUnderConstantTorque) {
  Plant plant(Parameters(0.0, 0.0));
  plant.Reset(0.0);
  for (int i = 0; i < 1000; ++i) plant.Step(1.8e-4 * 100.0, kDt);  // 100 rad/s^2 for 0.1 s
  EXPECT_NEAR(plant.speed_rad_s(), 10.0, 1e-9);
  EXPECT_NEAR(plant.angle_rad(), 0.5, 1e-3);  // semi-implicit Euler: O(dt) ahead
}

TEST(SaturateTorque, ClampsOnTheEffectiveMotorCurve) {
  const absl::StatusOr<planner::TorqueEnvelope> envelope =
      planner::TorqueEnvelope::Create(planner::ReferenceStage(), planner::EnvelopeOptions{});
  ASSERT_TRUE(envelope.ok()) << envelope.status();
  for (double rpm : {0.0, 1000.0, 2500.0, 3000.0}) {
    const double w = planner::RpmToRadPerS(rpm);
    bool saturated = false;
    const double limit = envelope->MotorTorque(w);
    EXPECT_DOUBLE_EQ(SaturateTorque(*envelope, 100.0, w, saturated), limit);
    EXPECT_TRUE(saturated);
    EXPECT_DOUBLE_EQ(SaturateTorque(*envelope, -100.0, -w, saturated), -limit);
    EXPECT_DOUBLE_EQ(SaturateTorque(*envelope, 0.5 * limit, w, saturated), 0.5 * limit);
    EXPECT_FALSE(saturated);
  }
}

TEST(Encoder, QuantisesToWholeCounts) {
  Encoder encoder(6400.0, 0.0, 1);
  EXPECT_EQ(encoder.Read(0.0), 0);
  EXPECT_EQ(encoder.Read(planner::kTwoPi), 6400);
  EXPECT_EQ(encoder.Read(encoder.CountsToRad(10.4)), 10);
  EXPECT_EQ(encoder.Read(encoder.CountsToRad(-10.6)), -11);
}

TEST(Encoder, NoiseHasTheConfiguredSpread) {
  Encoder encoder(6400.0, 3.0, 42);
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double c = static_cast<double>(encoder.Read(encoder.CountsToRad(1000.0)));
    sum += c;
    sum2 += c * c;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 1000.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), std::sqrt(9.0 + 1.0 / 12.0), 0.1);
}

TEST(SpeedObserver, TracksARampWithoutTheQuantisationSteps) {
  Encoder encoder(6400.0, 0.0, 1);
  SpeedObserver observer(kDt, 1000.0, 1.8e-4, 0.0, 0.0);
  observer.Reset(0.0);
  Plant plant(Parameters(0.0, 0.0));
  plant.Reset(0.0);
  const double torque = 1.8e-4 * 5000.0;  // 5000 rad/s^2
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    plant.Step(torque, kDt);
    observer.Update(torque,
                    encoder.CountsToRad(static_cast<double>(encoder.Read(plant.angle_rad()))));
    if (i > 50) worst = std::max(worst, std::fabs(observer.speed_rad_s() - plant.speed_rad_s()));
  }
  // One count per period is 9.8 rad/s; the estimate stays far closer.
  EXPECT_LT(worst, 2.5);
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage
