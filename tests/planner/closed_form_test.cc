// The closed forms of METHOD.md §6 against the fixed-step reference
// integrator, and their inverses against each other.
#include "shuttle/planner/closed_form.h"

#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/testing/reference_integrator.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

TEST(SegmentKinematics, MatchConstantAccelerationInTheLimit) {
  // c1 -> 0: w = a t, theta = a t^2 / 2.
  EXPECT_TRUE(NearRelative(SpeedGain(3.0, 1e-16, 2.0), 6.0, 1e-12));
  EXPECT_TRUE(NearRelative(AngleGain(1.0, 3.0, 1e-16, 2.0), 2.0 + 6.0, 1e-12));
  EXPECT_TRUE(NearRelative(TimeForSpeedGain(3.0, 1e-16, 6.0), 2.0, 1e-12));
}

TEST(SegmentKinematics, MatchTheExponentialSolution) {
  // dw/dt = c0 + c1 w, w(0) = w0: w(t) = (w0 + c0/c1) e^{c1 t} - c0/c1.
  const double c0 = 100.0, c1 = -3.0, w0 = 5.0, t = 0.4;
  const double w = (w0 + c0 / c1) * std::exp(c1 * t) - c0 / c1;
  EXPECT_TRUE(NearRelative(w0 + SpeedGain(c0 + c1 * w0, c1, t), w, 1e-13));
  const double theta = (w0 + c0 / c1) * (std::exp(c1 * t) - 1.0) / c1 - c0 / c1 * t;
  EXPECT_TRUE(NearRelative(AngleGain(w0, c0 + c1 * w0, c1, t), theta, 1e-13));
  EXPECT_TRUE(NearRelative(TimeForSpeedGain(c0 + c1 * w0, c1, w - w0), t, 1e-12));
  EXPECT_TRUE(std::isinf(TimeForSpeedGain(10.0, -1.0, 10.0))) << "never reaches the asymptote";
}

TEST(AccelerationProfile, AgreesWithTheReferenceIntegrator) {
  const auto env = TorqueEnvelope::Create(ReferenceStage(), {});
  ASSERT_TRUE(env.ok());
  const AccelerationProfile p(env->drive_acceleration(), env->speed_cap_rad_s());
  for (double t : {0.001, 0.01, 0.02, 0.04, 0.08, 0.2}) {
    const AccelerationProfile::State exact = p.AtTime(t);
    const ReferenceState ref = ReferenceFromRest(*env, t, 20000);
    // Tolerance: the reference locates the knots and RK4 at 20k steps is
    // ~1e-12 accurate on the exponential pieces: 1e-9 holds with margin.
    EXPECT_TRUE(NearRelative(exact.angle_rad, ref.angle_rad, 1e-9)) << "t = " << t;
    EXPECT_TRUE(NearRelative(exact.speed_rad_s, ref.speed_rad_s, 1e-9)) << "t = " << t;
  }
}

TEST(AccelerationProfile, InversesRoundTrip) {
  const auto env = TorqueEnvelope::Create(ReferenceStage(), {});
  ASSERT_TRUE(env.ok());
  const AccelerationProfile p(env->drive_acceleration(), env->speed_cap_rad_s());
  EXPECT_TRUE(p.reaches_top());
  for (double t : {1e-4, 0.003, 0.03, 0.05, 0.09, 0.5, 2.0}) {
    const AccelerationProfile::State s = p.AtTime(t);
    EXPECT_TRUE(NearRelative(p.TimeToAngle(s.angle_rad), t, 1e-12)) << "t = " << t;
    if (s.speed_rad_s < p.top_speed()) {
      EXPECT_TRUE(NearRelative(p.AtSpeed(s.speed_rad_s).time_s, t, 1e-10)) << "t = " << t;
    }
  }
}

TEST(AccelerationProfile, ApproachesAnAsymptoteWithoutReachingIt) {
  // a(w) = 100 - 2 w: asymptote at 50 rad/s below a cap of 80.
  AffineSegments a{{0.0, 80.0, 100.0, -2.0}};
  const AccelerationProfile p(a, 80.0);
  EXPECT_FALSE(p.reaches_top());
  EXPECT_NEAR(p.top_speed(), 50.0, 1e-12);
  const double t = 3.0;
  const AccelerationProfile::State s = p.AtTime(t);
  EXPECT_NEAR(s.speed_rad_s, 50.0 * (1.0 - std::exp(-2.0 * t)), 1e-10);
  EXPECT_TRUE(NearRelative(p.TimeToAngle(s.angle_rad), t, 1e-10));
}

}  // namespace
}  // namespace shuttle::planner
