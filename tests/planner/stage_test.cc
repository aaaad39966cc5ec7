// Effective inertia and friction of the stage model, against hand values.
#include "shuttle/planner/stage.h"

#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"
#include "shuttle/planner/drive_timing.h"
#include "shuttle/testing/readme_figures.h"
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

// The README's table of stage keys gives the reference stage's defaults, and
// its drive timing table the timing defaults: read back, so a default that
// changes without the README fails here (issue 25, item 9).
TEST(Stage, TheReadmesDefaultsAreTheReferenceStages) {
  const std::string readme = std::string(SHUTTLE_SOURCE_DIR) + "/README.md";
  const std::string marker = "| Key | Unit | Default (reference) | Valid | Meaning |";
  const StageModel s = ReferenceStage();
  const struct {
    const char* key;
    double value;
  } defaults[] = {
      {"motor.rotor_inertia_kg_m2", s.motor.rotor_inertia_kg_m2},
      {"motor.max_speed_rpm", s.motor.max_speed_rpm},
      {"motor.encoder_counts_per_rev", s.motor.encoder_counts_per_rev},
      {"screw.lead_m", s.screw.lead_m},
      {"screw.diameter_m", s.screw.diameter_m},
      {"screw.length_m", s.screw.length_m},
      {"screw.density_kg_m3", s.screw.density_kg_m3},
      {"screw.efficiency", s.screw.efficiency},
      {"platform_mass_kg", s.platform_mass_kg},
      {"load_kg", s.load_mass_kg},
      {"coupling_inertia_kg_m2", s.coupling_inertia_kg_m2},
      {"rail_friction_coefficient", s.rail_friction_coefficient},
      {"viscous_damping_n_m_s_per_rad", s.viscous_damping_n_m_s_per_rad},
      {"gravity_m_s2", s.gravity_m_s2},
      {"torque_floor_n_m", s.torque_floor_n_m},
      {"travel_m", s.travel_m},
  };
  for (const auto& d : defaults) {
    const std::vector<double> row =
        shuttle::testing::ReadmeTableRow(readme, marker, std::string("`") + d.key + "`");
    ASSERT_FALSE(row.empty()) << "no README row for " << d.key;
    // Printed to 4 significant digits at most.
    EXPECT_TRUE(NearRelative(row[0], d.value, 5e-4)) << d.key << ": README " << row[0];
  }
  const std::string timing = "| setting (PlanOptions / VendorSettings, CLI flag) | default |";
  const struct {
    const char* label;
    double value;
  } timing_defaults[] = {
      {"`ras_delay_ms`, `--ras-delay`", kDefaultRasDelayMs},
      {"`move_done_verify_ms`, `--move-done-verify`", kDefaultMoveDoneVerifyMs},
      {"`in_range_window_counts`, `--in-range-window`", kDefaultInRangeWindowCounts},
  };
  for (const auto& t : timing_defaults) {
    const std::vector<double> row = shuttle::testing::ReadmeTableRow(readme, timing, t.label);
    ASSERT_FALSE(row.empty()) << "no README row for " << t.label;
    EXPECT_EQ(row[0], t.value) << t.label;
  }
}

}  // namespace
}  // namespace shuttle::planner
