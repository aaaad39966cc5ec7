// The conversion layer's edge cases: stages that must survive the round trip
// to the wire, and reports that must stay finite.
#include "shuttle/server/wire/conversion.h"
#include "shuttle/testing/plan_on_wire.h"

#include <cmath>

#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"

namespace shuttle::server {
namespace {

// identified_stage carries whatever motor the run used: an inline motor (no
// catalogue name) must come back as the same curves, not as a failed lookup.
TEST(Conversion, AnInlineMotorSurvivesTheRoundTrip) {
  const Catalog catalog = Catalog::Embedded();
  planner::StageModel stage = planner::ReferenceStage();
  stage.motor.name = "inline";
  stage.motor.peak.points = {{0.0, 2.0}, {2000.0, 1.5}, {3000.0, 0.5}};
  stage.measured_inertia_kg_m2 = 2.5e-4;
  stage.measured_coulomb_n_m = 0.05;
  const v1::StageModel wire = ToWire(stage);
  EXPECT_TRUE(wire.motor().catalog_name().empty());
  const absl::StatusOr<planner::StageModel> back = ResolveStage(wire, catalog, "reference");
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->motor.peak.points.size(), 3u);
  EXPECT_DOUBLE_EQ(back->motor.peak.points[2].torque_n_m, 0.5);
  EXPECT_DOUBLE_EQ(back->EffectiveInertia(), 2.5e-4);
  EXPECT_DOUBLE_EQ(back->CoulombTorque(), 0.05);
}

// A rated curve that ends below the cycle's RMS speed: the thermal check has
// no rated torque there; the wire says "not continuous" with finite numbers.
TEST(Conversion, ThermalReportStaysFiniteWhereTheRatedCurveHasEnded) {
  planner::StageModel stage = planner::ReferenceStage();
  stage.motor.name = "inline";
  stage.motor.rated.points = {{0.0, 1.2}, {500.0, 1.0}};
  v1::PlanRequest request;
  request.mutable_max_rate()->set_stroke_m(0.04);
  request.set_omit_trajectory(true);
  const absl::StatusOr<v1::PlanResponse> plan = testing::PlanOnWire(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  ASSERT_TRUE(plan->has_thermal());
  const v1::Thermal& t = plan->thermal();
  EXPECT_FALSE(t.continuous());
  EXPECT_DOUBLE_EQ(t.rated_torque_n_m(), 0.0);
  for (double v : {t.thermal_load(), t.time_allowed_s(), t.rms_torque_n_m()}) {
    EXPECT_TRUE(std::isfinite(v)) << v;
  }
}

}  // namespace
}  // namespace shuttle::server
