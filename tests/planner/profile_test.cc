// Desired profiles: boundary values, peak speeds, and velocity/acceleration
// consistent with position (central differences).
#include "shuttle/planner/profile.h"

#include "gtest/gtest.h"

namespace shuttle::planner {
namespace {

class EveryProfile : public ::testing::TestWithParam<ProfileShape> {};

TEST_P(EveryProfile, StartsAndEndsAtRestAndReachesTheStroke) {
  const ProfileSpec spec{GetParam()};
  const double d = 0.04, f = 2.0;
  const Kinematics start = ProfileAt(spec, d, f, 0.0);
  const Kinematics half = ProfileAt(spec, d, f, 0.5);
  const Kinematics end = ProfileAt(spec, d, f, 1.0);
  EXPECT_NEAR(start.position_m, 0.0, 1e-15);
  EXPECT_NEAR(start.velocity_m_s, 0.0, 1e-15);
  EXPECT_NEAR(half.position_m, d, 1e-15);
  EXPECT_NEAR(half.velocity_m_s, 0.0, 1e-14);
  EXPECT_NEAR(end.position_m, 0.0, 1e-15);
  EXPECT_NEAR(end.velocity_m_s, 0.0, 1e-14);
}

TEST_P(EveryProfile, DerivativesMatchCentralDifferences) {
  const ProfileSpec spec{GetParam()};
  const double d = 0.03, f = 3.0, h = 1e-7;
  for (double phase = 0.013; phase < 1.0; phase += 0.0371) {
    const Kinematics k = ProfileAt(spec, d, f, phase);
    const double dt = h / f;
    const Kinematics lo = ProfileAt(spec, d, f, phase - h);
    const Kinematics hi = ProfileAt(spec, d, f, phase + h);
    EXPECT_NEAR((hi.position_m - lo.position_m) / (2 * dt), k.velocity_m_s,
                1e-6 * (1 + std::fabs(k.velocity_m_s)))
        << "phase " << phase;
    EXPECT_NEAR((hi.velocity_m_s - lo.velocity_m_s) / (2 * dt), k.acceleration_m_s2,
                1e-4 * (1 + std::fabs(k.acceleration_m_s2)))
        << "phase " << phase;
  }
}

TEST_P(EveryProfile, PeakSpeedIsTheLargestSampledSpeed) {
  const ProfileSpec spec{GetParam()};
  SampledTrajectory t;
  SampleProfile(spec, 0.05, 1.5, 4000, t);
  EXPECT_NEAR(t.velocity_m_s.abs().maxCoeff(), ProfilePeakSpeed(spec, 0.05, 1.5), 1e-6);
  EXPECT_EQ(t.size(), 4001);
  EXPECT_DOUBLE_EQ(t.time_s[4000], 1.0 / 1.5);
}

INSTANTIATE_TEST_SUITE_P(Shapes, EveryProfile,
                         ::testing::Values(ProfileShape::kTrapezoidal, ProfileShape::kTriangular,
                                           ProfileShape::kQuintic, ProfileShape::kSinusoidal,
                                           ProfileShape::kCycloidal),
                         [](const auto& info) { return ProfileShapeName(info.param); });

TEST(Trapezoid, UsesThePapersSplit) {
  // 4 cm at 2 Hz with 12.5 % ramps: V = D / (T (0.5 - r)) = 0.2133 m/s = 2560 rpm at 5 mm lead.
  const ProfileSpec spec;
  EXPECT_NEAR(ProfilePeakSpeed(spec, 0.04, 2.0), 0.04 / (0.5 * 0.375), 1e-15);
  EXPECT_NEAR(ProfileAt(spec, 0.04, 2.0, 0.25).velocity_m_s, 0.04 / (0.5 * 0.375), 1e-15);
  EXPECT_EQ(ProfileAt(spec, 0.04, 2.0, 0.2).acceleration_m_s2, 0.0) << "constant-velocity part";
  EXPECT_LT(ProfileAt(spec, 0.04, 2.0, 0.5).acceleration_m_s2, 0.0) << "decelerating through D";
}

}  // namespace
}  // namespace shuttle::planner
