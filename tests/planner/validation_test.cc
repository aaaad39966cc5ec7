// Every invalid input field gives INVALID_ARGUMENT (or OUT_OF_RANGE for the
// travel) naming the field and the value.
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "gtest/gtest.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct StageCase {
  std::string field;
  std::function<void(StageModel&)> spoil;
};

class InvalidStage : public ::testing::TestWithParam<StageCase> {};

TEST_P(InvalidStage, IsRefusedNamingTheField) {
  StageModel stage = ReferenceStage();
  GetParam().spoil(stage);
  const absl::Status s = stage.Validate();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_NE(s.message().find(GetParam().field), absl::string_view::npos) << s;
  // The field is typed: its C++ path, not a sentence to parse.
  const std::optional<base::FieldError> field = base::FieldErrorOf(s);
  ASSERT_TRUE(field.has_value()) << s;
  EXPECT_EQ(field->path, GetParam().field);
  // The planners refuse it the same way, without planning anything, naming
  // the stage they were given.
  const absl::Status max_rate = PlanMaxRate(stage, {0.04, {}}).status();
  EXPECT_EQ(max_rate.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(base::FieldErrorOf(max_rate)->path, "stage." + GetParam().field);
  const absl::Status fixed_rate = PlanFixedRate(stage, {}).status();
  EXPECT_EQ(fixed_rate.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(base::FieldErrorOf(fixed_rate)->path, "stage." + GetParam().field);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, InvalidStage,
    ::testing::Values(
        StageCase{"platform_mass_kg", [](StageModel& s) { s.platform_mass_kg = -1; }},
        StageCase{"load_mass_kg", [](StageModel& s) { s.load_mass_kg = kNaN; }},
        StageCase{"screw.lead_m", [](StageModel& s) { s.screw.lead_m = 0; }},
        StageCase{"screw.efficiency", [](StageModel& s) { s.screw.efficiency = 1.5; }},
        StageCase{"screw.diameter_m", [](StageModel& s) { s.screw.diameter_m = -0.01; }},
        StageCase{"screw.length_m", [](StageModel& s) { s.screw.length_m = kNaN; }},
        StageCase{"screw.density_kg_m3", [](StageModel& s) { s.screw.density_kg_m3 = 0; }},
        StageCase{"coupling_inertia_kg_m2", [](StageModel& s) { s.coupling_inertia_kg_m2 = -1; }},
        StageCase{"rail_friction_coefficient",
                  [](StageModel& s) { s.rail_friction_coefficient = -0.1; }},
        StageCase{"viscous_damping_n_m_s_per_rad",
                  [](StageModel& s) { s.viscous_damping_n_m_s_per_rad = INFINITY; }},
        StageCase{"torque_floor_n_m", [](StageModel& s) { s.torque_floor_n_m = -0.1; }},
        StageCase{"gravity_m_s2", [](StageModel& s) { s.gravity_m_s2 = kNaN; }},
        StageCase{"travel_m", [](StageModel& s) { s.travel_m = -1; }},
        StageCase{"motor.rotor_inertia_kg_m2",
                  [](StageModel& s) { s.motor.rotor_inertia_kg_m2 = -1e-4; }},
        StageCase{"motor.max_speed_rpm", [](StageModel& s) { s.motor.max_speed_rpm = 0; }},
        StageCase{"motor.encoder_counts_per_rev",
                  [](StageModel& s) { s.motor.encoder_counts_per_rev = 0; }},
        StageCase{"motor.peak", [](StageModel& s) { s.motor.peak.points.clear(); }},
        StageCase{"motor.peak.points[1].speed_rpm",
                  [](StageModel& s) { s.motor.peak.points[1].speed_rpm = 0; }},
        StageCase{"motor.rated.points[2].torque_n_m",
                  [](StageModel& s) { s.motor.rated.points[2].torque_n_m = -1; }},
        StageCase{"motor.peak.points[0].torque_n_m",
                  [](StageModel& s) { s.motor.peak.points[0].torque_n_m = 0; }}),
    [](const ::testing::TestParamInfo<StageCase>& info) {
      std::string name;
      for (char c : info.param.field) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

TEST(Validation, RequestFieldsAreNamed) {
  const StageModel stage = ReferenceStage();
  // `field` is the typed path, from the arguments the planner was given.
  const auto expect = [](const absl::Status& s, absl::StatusCode code, const std::string& field) {
    EXPECT_EQ(s.code(), code) << s;
    EXPECT_NE(s.message().find(field), absl::string_view::npos) << s;
    const std::optional<base::FieldError> typed = base::FieldErrorOf(s);
    ASSERT_TRUE(typed.has_value()) << s;
    EXPECT_EQ(typed->path, field) << s;
  };
  expect(PlanMaxRate(stage, {-0.01, {}}).status(), absl::StatusCode::kInvalidArgument, "stroke_m");
  expect(PlanMaxRate(stage, {kNaN, {}}).status(), absl::StatusCode::kInvalidArgument, "stroke_m");
  expect(PlanMaxRate(stage, {0.5, {}}).status(), absl::StatusCode::kOutOfRange, "stroke_m");
  expect(PlanStrokeForRate(stage, {0, {}}).status(), absl::StatusCode::kInvalidArgument,
         "cycle_hz");
  ServoOptions options;
  options.planner.nodes = 202;
  expect(PlanMaxRate(stage, {0.04, options}).status(), absl::StatusCode::kInvalidArgument,
         "options.planner.nodes");
  options.planner.nodes = 10'000'000;
  expect(PlanMaxRate(stage, {0.04, options}).status(), absl::StatusCode::kInvalidArgument,
         "options.planner.nodes");
  options = {};
  options.dwell_ms = -1;
  expect(PlanMaxRate(stage, {0.04, options}).status(), absl::StatusCode::kInvalidArgument,
         "options.dwell_ms");
  options = {};
  options.timing.ras_delay_ms = 61;
  expect(PlanMaxRate(stage, {0.04, options}).status(), absl::StatusCode::kInvalidArgument,
         "options.timing.ras_delay_ms");

  FixedRateRequest request;
  request.profile.ramp_fraction = 0.3;
  expect(PlanFixedRate(stage, request).status(), absl::StatusCode::kInvalidArgument,
         "profile.ramp_fraction");
  request = {};
  request.cycle_hz = -2;
  expect(PlanFixedRate(stage, request).status(), absl::StatusCode::kInvalidArgument, "cycle_hz");

  VendorSettings vs{19200, 3000, 299880, 1, 0};
  vs.vel_limit_rpm = 5000;
  expect(PredictVendorCycle(stage, EnvelopeOptions{}, vs).status(),
         absl::StatusCode::kInvalidArgument, "vendor_settings.vel_limit_rpm");
  vs = {0, 3000, 299880, 1, 0};
  expect(PredictVendorCycle(stage, EnvelopeOptions{}, vs).status(),
         absl::StatusCode::kInvalidArgument, "vendor_settings.distance_counts");
  vs = {19200, 3000, kNaN, 1, 0};
  expect(PredictVendorCycle(stage, EnvelopeOptions{}, vs).status(),
         absl::StatusCode::kInvalidArgument, "vendor_settings.acc_limit_rpm_s");
  vs = {19200 * 100, 3000, 299880, 1, 0};
  expect(PredictVendorCycle(stage, EnvelopeOptions{}, vs).status(), absl::StatusCode::kOutOfRange,
         "vendor_settings.distance_counts");
}

TEST(Validation, AMotorThatCannotOvercomeFrictionReachesNoStroke) {
  StageModel stage = ReferenceStage();
  stage.torque_floor_n_m = 0.0;
  stage.rail_friction_coefficient = 0.5;
  stage.load_mass_kg = 100000;  // Coulomb torque far above the 5.65 N m peak
  const absl::Status s = PlanMaxRate(stage, {0.04, {}}).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_NE(s.message().find("no stroke can be reached"), absl::string_view::npos) << s;
  EXPECT_EQ(base::FieldErrorOf(s)->path, "stage.motor.peak.points[0].torque_n_m");
}

TEST(Validation, RatedLevelNeedsARatedCurve) {
  StageModel stage = ReferenceStage();
  stage.motor.rated.points.clear();
  ServoOptions options;
  options.planner.envelope.level = TorqueLevel::kRated;
  const absl::Status s = PlanMaxRate(stage, {0.04, options}).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("torque_level"), absl::string_view::npos) << s;
  EXPECT_EQ(base::FieldErrorOf(s)->path, "torque_level");
}

}  // namespace
}  // namespace shuttle::planner
