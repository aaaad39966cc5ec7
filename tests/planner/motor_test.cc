// Torque-speed curve interpolation, validation and the motor catalogue.
#include "shuttle/planner/motor.h"

#include "gtest/gtest.h"
#include "shuttle/planner/motor_catalog.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

TorqueSpeedCurve ReferenceCurve() { return {{{0, 5.65}, {2000, 5.65}, {3000, 0.9}}}; }

TEST(TorqueSpeedCurve, InterpolatesLinearlyAndIsZeroPastTheLastPoint) {
  const TorqueSpeedCurve c = ReferenceCurve();
  EXPECT_DOUBLE_EQ(c.TorqueAt(0.0), 5.65);
  EXPECT_DOUBLE_EQ(c.TorqueAt(RpmToRadPerS(1000)), 5.65);
  EXPECT_NEAR(c.TorqueAt(RpmToRadPerS(2500)), 0.5 * (5.65 + 0.9), 1e-12);
  EXPECT_NEAR(c.TorqueAt(RpmToRadPerS(3000)), 0.9, 1e-9);
  EXPECT_EQ(c.TorqueAt(RpmToRadPerS(3001)), 0.0);
  EXPECT_DOUBLE_EQ(c.TorqueAt(-RpmToRadPerS(1000)), 5.65) << "symmetric in speed";
}

TEST(TorqueSpeedCurve, ValidationNamesThePoint) {
  TorqueSpeedCurve c = ReferenceCurve();
  c.points[2].speed_rpm = 2000;
  absl::Status s = c.Validate("motor.peak");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("motor.peak.points[2].speed_rpm"), absl::string_view::npos) << s;

  c = ReferenceCurve();
  c.points[1].torque_n_m = std::nan("");
  s = c.Validate("motor.peak");
  EXPECT_NE(s.message().find("points[1].torque_n_m"), absl::string_view::npos) << s;

  EXPECT_EQ(TorqueSpeedCurve{}.Validate("motor.peak").code(), absl::StatusCode::kInvalidArgument);
  c = ReferenceCurve();
  c.points[0].speed_rpm = 10;
  EXPECT_NE(c.Validate("x").message().find("start at 0 rpm"), absl::string_view::npos);
}

TEST(MotorCatalog, EmbedsTheReferenceMotorWithItsCaveats) {
  const absl::StatusOr<MotorModel> m = EmbeddedMotor(kReferenceMotorName);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->peak.points.size(), 3u);
  EXPECT_DOUBLE_EQ(m->peak.points[0].torque_n_m, 5.65);
  EXPECT_DOUBLE_EQ(m->rated.points[1].torque_n_m, 2.0);
  EXPECT_DOUBLE_EQ(m->rotor_inertia_kg_m2, 1.5e-4);
  EXPECT_DOUBLE_EQ(m->encoder_counts_per_rev, 6400);
  EXPECT_DOUBLE_EQ(m->max_speed_rpm, 3000);
  EXPECT_NE(m->notes.find("ESTIMATE (not manufacturer data)"), std::string::npos);
}

TEST(MotorCatalog, UnknownMotorListsTheKnownOnes) {
  const absl::StatusOr<MotorModel> m = EmbeddedMotor("nope");
  EXPECT_EQ(m.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(m.status().message().find(kReferenceMotorName), absl::string_view::npos);
}

TEST(MotorCatalog, ParseErrorsNameTheLine) {
  EXPECT_NE(ParseMotorCsv("m", "rpm,peak_nm\n0,abc\n").status().message().find("line 2"),
            absl::string_view::npos);
  EXPECT_NE(ParseMotorCsv("m", "speed,torque\n").status().message().find("header"),
            absl::string_view::npos);
  EXPECT_NE(ParseMotorCsv("m", "#@ colour = 3\nrpm,peak_nm\n0,1\n").status().message().find(
                "unknown fact"),
            absl::string_view::npos);
  const absl::StatusOr<MotorModel> ok = ParseMotorCsv("m", "rpm,peak_nm\n0,2\n1000,1\n");
  ASSERT_TRUE(ok.ok()) << ok.status();
  EXPECT_TRUE(ok->rated.empty());
}

TEST(MotorCatalog, ThermalConstantsAreFactsOrUnknown) {
  const absl::StatusOr<MotorModel> with =
      ParseMotorCsv("m",
                    "#@ thermal_time_constant_s = 1500\n#@ motor_constant_n_m_per_sqrt_w = 0.35\n"
                    "rpm,peak_nm\n0,2\n1000,1\n");
  ASSERT_TRUE(with.ok()) << with.status();
  ASSERT_TRUE(with->thermal_time_constant_s.has_value());
  EXPECT_DOUBLE_EQ(*with->thermal_time_constant_s, 1500.0);
  EXPECT_DOUBLE_EQ(*with->motor_constant_n_m_per_sqrt_w, 0.35);
  // The reference motor's are not published: unknown, so plans say they use a placeholder.
  const absl::StatusOr<MotorModel> reference = ParseMotorCsv("m", "rpm,peak_nm\n0,2\n1000,1\n");
  ASSERT_TRUE(reference.ok());
  EXPECT_FALSE(reference->thermal_time_constant_s.has_value());
  EXPECT_NE(ParseMotorCsv("m", "#@ thermal_time_constant_s = -1\nrpm,peak_nm\n0,1\n")
                .status()
                .message()
                .find("thermal_time_constant_s"),
            absl::string_view::npos);
}

}  // namespace
}  // namespace shuttle::planner
