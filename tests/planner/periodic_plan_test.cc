// The periodic fixed-rate plan: hand-computed strokes, the reference 4 cm /
// 2 Hz trapezoid beside the paper's real-torque result, the other bounds.
#include "shuttle/planner/periodic_plan.h"

#include <cmath>
#include <iostream>

#include "absl/strings/str_format.h"
#include "gtest/gtest.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

StageModel FlatCurveStage(double torque, double b) {
  StageModel s = ReferenceStage();
  s.motor.peak.points = {{0.0, torque}, {100000.0, torque}};
  s.motor.max_speed_rpm = 6000.0;
  s.rail_friction_coefficient = 0.0;
  s.viscous_damping_n_m_s_per_rad = b;
  s.torque_floor_n_m = 0.0;
  return s;
}

// Asserts the plan is the profile itself, periodic, inside the effective curve.
void ExpectPeriodicAndFeasible(const StageModel& stage, const PeriodicPlanRequest& request,
                               const PeriodicPlan& plan) {
  const auto env = TorqueEnvelope::Create(stage, request.envelope);
  ASSERT_TRUE(env.ok());
  const SampledTrajectory& t = plan.trajectory;
  const Eigen::Index last = t.size() - 1;
  EXPECT_EQ(t.size(), request.nodes + 1);
  EXPECT_NEAR(t.position_m[last], t.position_m[0], 1e-15);
  EXPECT_NEAR(t.velocity_m_s[last], 0.0, 1e-15);
  EXPECT_NEAR(t.position_m.maxCoeff(), plan.stroke_m, 1e-12 * plan.stroke_m);
  for (Eigen::Index k = 0; k <= last; ++k) {
    const Kinematics want =
        ProfileAt(request.profile, plan.stroke_m, request.cycle_hz, double(k) / request.nodes);
    EXPECT_DOUBLE_EQ(t.position_m[k], want.position_m) << k;
    const double w = t.velocity_m_s[k] / stage.MetresPerRadian();
    EXPECT_LE(std::fabs(t.motor_torque_n_m[k]), env->MotorTorque(w) * (1 + 1e-9)) << k;
    EXPECT_LE(std::fabs(w), env->speed_cap_rad_s() * (1 + 1e-12)) << k;
  }
  EXPECT_LE(plan.torque_utilisation, 1.0 + 1e-9);
}

TEST(PeriodicPlan, SinusoidWithoutFrictionScalesToTheStandstillTorque) {
  // x = D (1 - cos 2 pi f t) / 2 peaks in acceleration at rest: I D (2 pi f)^2 / (2 r) = T.
  const StageModel stage = FlatCurveStage(3.0, 0.0);
  PeriodicPlanRequest request;
  request.profile.shape = ProfileShape::kSinusoidal;
  request.cycle_hz = 5.0;
  request.envelope.friction = false;
  const auto plan = PlanPeriodic(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  const double wf = kTwoPi * 5.0;
  const double expected =
      2.0 * stage.MetresPerRadian() * 3.0 / (stage.EffectiveInertia() * wf * wf);
  EXPECT_TRUE(NearRelative(plan->stroke_m, expected, 1e-11));
  EXPECT_EQ(plan->binding.limit, Limit::kTorqueEnvelope);
  EXPECT_EQ(plan->binding_node, 0);
  EXPECT_NEAR(plan->torque_utilisation, 1.0, 1e-11);
  ExpectPeriodicAndFeasible(stage, request, *plan);
}

TEST(PeriodicPlan, TrapezoidWithViscousFrictionBindsAtTheEndOfTheRamp) {
  // Per metre of stroke: V = f / 0.375, a = V / (0.125 T). The last ramp node
  // (k = 24 of 200) runs at 24/25 V and full a: D = T / (I a / r + b (24/25) V / r).
  const double torque = 3.0, b = 0.01, f = 2.0;
  const StageModel stage = FlatCurveStage(torque, b);
  PeriodicPlanRequest request;
  request.cycle_hz = f;
  const auto plan = PlanPeriodic(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  const double r = stage.MetresPerRadian();
  const double v_hat = f / 0.375, a_hat = v_hat * f / 0.125;
  const double expected =
      torque / (stage.EffectiveInertia() * a_hat / r + b * (24.0 / 25.0) * v_hat / r);
  EXPECT_TRUE(NearRelative(plan->stroke_m, expected, 1e-11));
  // Node 124 (the return's last ramp node) ties with it; rounding picks either.
  EXPECT_TRUE(plan->binding_node == 24 || plan->binding_node == 124) << plan->binding_node;
  EXPECT_EQ(plan->binding.limit, Limit::kTorqueEnvelope);
  ExpectPeriodicAndFeasible(stage, request, *plan);
}

// On an envelope the caller built (a Plan's, shared by its reports) the plan
// is the one the stage-only call makes.
TEST(PeriodicPlan, OnABuiltEnvelopeIsTheSamePlan) {
  const StageModel stage = ReferenceStage();
  PeriodicPlanRequest request;
  request.envelope.level = TorqueLevel::kRated;
  const auto env = TorqueEnvelope::Create(stage, request.envelope);
  ASSERT_TRUE(env.ok());
  const auto own = PlanPeriodic(stage, request);
  const auto shared = PlanPeriodic(stage, *env, request);
  ASSERT_TRUE(own.ok() && shared.ok());
  EXPECT_EQ(shared->stroke_m, own->stroke_m);
  EXPECT_EQ(shared->binding_node, own->binding_node);
  EXPECT_EQ(shared->peak_motor_torque_n_m, own->peak_motor_torque_n_m);
}

TEST(PeriodicPlan, ReferenceFourCmTwoHzBesideThePapersRealTorqueResult) {
  const StageModel stage = ReferenceStage();
  PeriodicPlanRequest request;  // trapezoid, 0.125 ramps, 2 Hz, 200 nodes, peak, friction
  const auto plan = PlanPeriodic(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  ExpectPeriodicAndFeasible(stage, request, *plan);
  FixedRateRequest fixed;  // the paper's example: 4 cm at 2 Hz
  const auto paper = PlanFixedRate(stage, fixed);
  fixed.options.mode = PlannerMode::kPhysical;
  const auto physical = PlanFixedRate(stage, fixed);
  ASSERT_TRUE(paper.ok() && physical.ok());
  std::cout << absl::StrFormat(
      "periodic plan: %.4f cm at 2 Hz (binding %s at %.0f rpm, node %d, peak %.0f rpm, peak "
      "torque %.3f N m, RMS %.3f N m)\n"
      "paper real torque (4 cm asked): achieved %.4f cm, drift %.3f mm, %.1f mm/s, %d capped\n"
      "physical real torque (4 cm asked): achieved %.4f cm, drift %.3f mm, %.1f mm/s, %d capped\n",
      100 * plan->stroke_m, LimitName(plan->binding.limit), plan->binding.at_speed_rpm,
      plan->binding_node, plan->peak_rpm, plan->peak_motor_torque_n_m, plan->rms_motor_torque_n_m,
      100 * paper->achieved_stroke_m, 1e3 * paper->end_position_drift_m,
      1e3 * paper->end_velocity_drift_m_s, paper->capped_nodes, 100 * physical->achieved_stroke_m,
      1e3 * physical->end_position_drift_m, 1e3 * physical->end_velocity_drift_m_s,
      physical->capped_nodes);
  // The paper bounds the net torque by T_eff at every node, braking included,
  // so it caps at 4 cm; the effective curve (friction helps braking) is the
  // bound here, as in the physical real-torque branch: the periodic plan is
  // at least 4 cm exactly when that branch caps nothing at 4 cm.
  EXPECT_GT(paper->capped_nodes, 0);
  if (physical->capped_nodes == 0) {
    EXPECT_GE(plan->stroke_m, 0.04);
  } else {
    EXPECT_LT(plan->stroke_m, 0.04);
  }
  EXPECT_GT(plan->stroke_m, 0.03);
  EXPECT_LT(plan->stroke_m, 0.05);
  EXPECT_TRUE(plan->binding.limit == Limit::kTorqueEnvelope ||
              plan->binding.limit == Limit::kTorqueFloor);
  // Just past the plan, some node leaves the envelope.
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  SampledTrajectory longer;
  SampleProfile(request.profile, plan->stroke_m * (1 + 1e-6), 2.0, 200, longer);
  bool outside = false;
  for (Eigen::Index k = 0; k < longer.size(); ++k) {
    const double w = longer.velocity_m_s[k] / stage.MetresPerRadian();
    const double motor =
        env->inertia_kg_m2() * longer.acceleration_m_s2[k] / stage.MetresPerRadian() +
        env->FrictionTorque(w);
    outside |= std::fabs(motor) > env->MotorTorque(w);
  }
  EXPECT_TRUE(outside);
}

TEST(PeriodicPlan, SlowRatesAreBoundByTravelOrSpeedCap) {
  StageModel stage = ReferenceStage();  // 0.3 m travel
  PeriodicPlanRequest request;
  request.profile.shape = ProfileShape::kSinusoidal;
  request.cycle_hz = 0.2;  // the cap allows 0.398 m
  auto plan = PlanPeriodic(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->binding.limit, Limit::kTravel);
  EXPECT_DOUBLE_EQ(plan->stroke_m, 0.30);
  stage.travel_m = 0.0;
  plan = PlanPeriodic(stage, request);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->binding.limit, Limit::kSpeedCap);
  EXPECT_TRUE(NearRelative(plan->stroke_m,
                           RpmToRadPerS(3000.0) * stage.MetresPerRadian() / (kPi * 0.2), 1e-12));
  EXPECT_TRUE(NearRelative(plan->peak_rpm, 3000.0, 1e-9));
  ExpectPeriodicAndFeasible(stage, request, *plan);
}

TEST(PeriodicPlan, RejectsBadRequests) {
  const StageModel stage = ReferenceStage();
  PeriodicPlanRequest request;
  request.cycle_hz = 0.0;
  EXPECT_EQ(PlanPeriodic(stage, request).status().code(), absl::StatusCode::kInvalidArgument);
  request.cycle_hz = 2.0;
  request.nodes = 3;
  EXPECT_EQ(PlanPeriodic(stage, request).status().code(), absl::StatusCode::kInvalidArgument);
  request.nodes = 200;
  request.profile.ramp_fraction = 0.3;
  EXPECT_EQ(PlanPeriodic(stage, request).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace shuttle::planner
