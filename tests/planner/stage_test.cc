// Effective inertia and friction of the stage model, against hand values.
#include "shuttle/planner/stage.h"

#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

TEST(Stage, ScrewInertiaIsASolidCylinder) {
  BallScrew screw;
  screw.diameter_m = 0.02;
  screw.length_m = 0.5;
  screw.density_kg_m3 = 8000;
  // pi * 8000 * 0.5 * 0.02^4 / 32 = 6.2832e-5
  EXPECT_TRUE(NearRelative(screw.Inertia(), kPi * 8000 * 0.5 * 1.6e-7 / 32, 1e-12));
  screw.inertia_kg_m2 = 1e-5;
  EXPECT_EQ(screw.Inertia(), 1e-5) << "a catalogue value overrides the geometry";
}

TEST(Stage, LoadRaisesPlatformInertiaAndCoulombTorque) {
  const StageModel empty = ReferenceStage(0.0);
  const StageModel loaded = ReferenceStage(LbToKg(40));
  const double r2 = std::pow(0.005 / kTwoPi, 2);
  EXPECT_TRUE(NearRelative(loaded.PlatformInertia(), (2.0 + LbToKg(40)) * r2, 1e-12));
  EXPECT_GT(loaded.EffectiveInertia(), empty.EffectiveInertia());
  // mu (m_p + m_l) g L / (2 pi eta) = 0.003 * 2 * 9.81 * 0.005 / (2 pi 0.96)
  EXPECT_TRUE(NearRelative(empty.CoulombTorque(), 0.003 * 2 * 9.81 * 0.005 / (kTwoPi * 0.96),
                           1e-12));
  EXPECT_TRUE(NearRelative(loaded.CoulombTorque() / empty.CoulombTorque(),
                           (2.0 + LbToKg(40)) / 2.0, 1e-12));
}

TEST(Stage, ReferenceStageIsValid) { EXPECT_TRUE(ReferenceStage().Validate().ok()); }

}  // namespace
}  // namespace shuttle::planner
