// The time-optimal stroke: hand-computed cases, the reference stage beside
// the symmetric and paper-compatible max rates, the sampled cycle, errors.
#include "shuttle/planner/time_optimal.h"

#include <cmath>
#include <iostream>

#include "absl/strings/str_format.h"
#include "gtest/gtest.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"
#include "shuttle/testing/reference_integrator.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

// The reference stage with a flat torque curve (`torque` N m up to far past
// the cap), no Coulomb friction and no floor; viscous damping `b`.
StageModel FlatCurveStage(double torque, double b, double max_rpm) {
  StageModel s = ReferenceStage();
  s.motor.peak.points = {{0.0, torque}, {100000.0, torque}};
  s.motor.max_speed_rpm = max_rpm;
  s.rail_friction_coefficient = 0.0;
  s.viscous_damping_n_m_s_per_rad = b;
  s.torque_floor_n_m = 0.0;
  return s;
}

TEST(TimeOptimal, ConstantAccelerationIsTheBangBangTriangleOrTrapezoid) {
  // No friction: a = T / I both ways, so the optimum is the symmetric
  // triangle 2 sqrt(theta / a), or with the cap theta / w_cap + w_cap / a.
  const StageModel stage = FlatCurveStage(1.8, 0.0, 3000.0);
  const double a = 1.8 / stage.EffectiveInertia();
  const double cap = RpmToRadPerS(3000.0);
  const double r = stage.MetresPerRadian();
  TimeOptimalRequest request;
  request.envelope.friction = false;
  request.stroke_m = 0.005;  // sqrt(theta a) = 251 rad/s < the 314 rad/s cap
  auto plan = PlanTimeOptimal(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  double theta = 0.005 / r;
  EXPECT_TRUE(NearRelative(plan->move_time_s, 2.0 * std::sqrt(theta / a), 1e-12));
  EXPECT_TRUE(NearRelative(plan->switch_position_m, 0.0025, 1e-10));
  EXPECT_TRUE(NearRelative(plan->peak_speed_rpm, RadPerSToRpm(std::sqrt(theta * a)), 1e-12));
  EXPECT_EQ(plan->cruise_time_s, 0.0);
  EXPECT_EQ(plan->binding.limit, Limit::kTorqueEnvelope);
  // Braking equals accelerating here: the symmetric max trajectory is optimal too.
  EXPECT_NEAR(plan->gain_over_symmetric, 0.0, 1e-10);

  request.stroke_m = 0.04;  // reaches the cap: cruise
  plan = PlanTimeOptimal(stage, request);
  ASSERT_TRUE(plan.ok());
  theta = 0.04 / r;
  EXPECT_TRUE(NearRelative(plan->move_time_s, theta / cap + cap / a, 1e-12));
  EXPECT_TRUE(NearRelative(plan->cruise_time_s, theta / cap - cap / a, 1e-10));
  EXPECT_TRUE(plan->reaches_speed_cap);
  EXPECT_EQ(plan->binding.limit, Limit::kSpeedCap);
  EXPECT_NEAR(plan->gain_over_symmetric, 0.0, 1e-10);
  EXPECT_TRUE(NearRelative(plan->cycle_hz, 1.0 / (2.0 * plan->move_time_s), 1e-15));
}

TEST(TimeOptimal, ViscousFrictionHelpsBrakingByTheHandFormula) {
  // Flat curve T, viscous b only: a_up = (T - b w) / I, a_down = (T + b w) / I.
  // Distances to reach / stop from w (integrating w dw / a):
  //   up(w)   = (I/b) (-w - (T/b) ln(1 - b w / T))
  //   down(w) = (I/b) ( w - (T/b) ln(1 + b w / T))
  // and times t_up = -(I/b) ln(1 - b w / T), t_down = (I/b) ln(1 + b w / T).
  const double torque = 5.0, b = 0.01;
  const StageModel stage = FlatCurveStage(torque, b, 6000.0);  // cap 628 rad/s, asymptote 500
  const double inertia = stage.EffectiveInertia();
  const double theta = 0.01 / stage.MetresPerRadian();
  const auto up = [&](double w) {
    return inertia / b * (-w - torque / b * std::log1p(-b * w / torque));
  };
  const auto down = [&](double w) {
    return inertia / b * (w - torque / b * std::log1p(b * w / torque));
  };
  double lo = 0.0, hi = torque / b;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (up(mid) + down(mid) < theta ? lo : hi) = mid;
  }
  const double w_s = 0.5 * (lo + hi);
  const double t_up = -inertia / b * std::log1p(-b * w_s / torque);
  const double t_down = inertia / b * std::log1p(b * w_s / torque);

  TimeOptimalRequest request;
  request.stroke_m = 0.01;
  const auto plan = PlanTimeOptimal(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_TRUE(NearRelative(plan->switch_speed_rpm, RadPerSToRpm(w_s), 1e-10));
  EXPECT_TRUE(NearRelative(plan->accelerate_time_s, t_up, 1e-10));
  EXPECT_TRUE(NearRelative(plan->brake_time_s, t_down, 1e-10));
  EXPECT_TRUE(NearRelative(plan->move_time_s, t_up + t_down, 1e-10));
  EXPECT_TRUE(NearRelative(plan->switch_position_m, up(w_s) * stage.MetresPerRadian(), 1e-9));
  EXPECT_GT(plan->switch_position_m, 0.005);  // braking is stronger: switch past the middle
  EXPECT_GT(plan->gain_over_symmetric, 0.0);
}

TEST(TimeOptimal, ReferenceStrokesBesideTheSymmetricAndPaperRates) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  ServoOptions physical;
  physical.planner.mode = PlannerMode::kPhysical;
  std::cout << "stroke_cm  f_opt_hz  f_sym_phys_hz  f_paper_hz  gain_sym_%  gain_paper_%  "
               "peak_rpm  switch_at_%D  binding\n";
  for (double cm : {1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 7.5, 10.0}) {
    TimeOptimalRequest request;
    request.stroke_m = cm / 100.0;
    const auto plan = PlanTimeOptimal(stage, request);
    ASSERT_TRUE(plan.ok()) << plan.status();
    const auto symmetric = PlanMaxRate(stage, {request.stroke_m, physical});
    ASSERT_TRUE(symmetric.ok());
    EXPECT_TRUE(NearRelative(plan->symmetric_cycle_hz, symmetric->cycle_hz, 1e-15)) << cm;
    EXPECT_GE(plan->cycle_hz, plan->symmetric_cycle_hz) << cm;
    EXPECT_GT(plan->gain_over_symmetric, 0.0) << cm;
    // Independent check of the bang-bang move by fixed RK4 steps (the vendor
    // reference with no acceleration limit and the cap as velocity limit).
    VendorSettings unlimited{1, stage.motor.max_speed_rpm, 1e12, 0.0, 0.0};
    const double ref =
        ReferenceVendorMoveTime(*env, request.stroke_m / stage.MetresPerRadian(), unlimited, 1e-6);
    EXPECT_TRUE(NearRelative(plan->move_time_s, ref, 1e-5)) << cm;
    std::cout << absl::StrFormat(
        "%9.1f  %8.4f  %13.4f  %10.4f  %10.2f  %12.2f  %8.1f  %12.1f  %s\n", cm, plan->cycle_hz,
        plan->symmetric_cycle_hz, plan->paper_method_cycle_hz, 100 * plan->gain_over_symmetric,
        100 * plan->gain_over_paper, plan->peak_speed_rpm,
        100 * plan->switch_position_m / request.stroke_m, LimitName(plan->binding.limit));
  }
}

TEST(TimeOptimal, DwellAddsPerMove) {
  TimeOptimalRequest request;
  request.stroke_m = 0.02;
  const auto a = PlanTimeOptimal(ReferenceStage(), request);
  request.dwell_ms = 5.0;
  const auto b = PlanTimeOptimal(ReferenceStage(), request);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(NearRelative(1.0 / b->cycle_hz - 1.0 / a->cycle_hz, 0.010, 1e-10));
  EXPECT_TRUE(
      NearRelative(1.0 / b->symmetric_cycle_hz - 1.0 / a->symmetric_cycle_hz, 0.010, 1e-10));
  EXPECT_GE(b->cycle_hz, b->symmetric_cycle_hz);
}

TEST(TimeOptimal, BindingFollowsTheStroke) {
  const StageModel stage = ReferenceStage();
  TimeOptimalRequest request;
  request.stroke_m = 0.002;
  auto plan = PlanTimeOptimal(stage, request);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->binding.limit, Limit::kTorqueEnvelope);
  EXPECT_FALSE(plan->leans_on_torque_floor);
  request.stroke_m = 0.25;
  plan = PlanTimeOptimal(stage, request);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->binding.limit, Limit::kSpeedCap);
  EXPECT_TRUE(plan->reaches_speed_cap);
  EXPECT_TRUE(plan->leans_on_torque_floor);
  EXPECT_NEAR(plan->peak_speed_rpm, 3000.0, 1e-6);
}

TEST(TimeOptimal, SampledCycleReachesTheStrokeOnTheEnvelope) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  const double r = stage.MetresPerRadian();
  for (double stroke : {0.015, 0.04, 0.2}) {
    const TimeOptimalMove m = SolveTimeOptimalMove(*env, stroke / r);
    const double dwell = 0.003;
    SampledTrajectory cycle;
    SampleTimeOptimalCycle(*env, r, stroke / r, dwell, 2000, cycle);
    ASSERT_EQ(cycle.size(), 2001);
    EXPECT_TRUE(NearRelative(cycle.time_s[2000], 2.0 * (m.move_time_s + dwell), 1e-14));
    EXPECT_NEAR(cycle.position_m[1000], stroke, 1e-12);  // T/2: at the far end, at rest
    EXPECT_EQ(cycle.velocity_m_s[1000], 0.0);
    EXPECT_NEAR(cycle.position_m.maxCoeff(), stroke, 1e-9 * stroke);
    EXPECT_GE(cycle.position_m.minCoeff(), -1e-12);
    EXPECT_EQ(cycle.position_m[2000], cycle.position_m[0]);
    EXPECT_EQ(cycle.motor_torque_n_m[2000], cycle.motor_torque_n_m[0]);
    int braking_nodes = 0;
    for (Eigen::Index k = 0; k < cycle.size(); ++k) {
      const double w = cycle.velocity_m_s[k] / r;
      EXPECT_LE(std::fabs(w), env->speed_cap_rad_s() * (1 + 1e-12)) << k;
      const double bound = env->MotorTorque(w);
      EXPECT_LE(std::fabs(cycle.motor_torque_n_m[k]), bound * (1 + 1e-12)) << k;
      // Braking (speed and acceleration opposed) runs on the effective curve itself.
      if (w * cycle.acceleration_m_s2[k] < 0.0) {
        ++braking_nodes;
        EXPECT_TRUE(NearRelative(std::fabs(cycle.motor_torque_n_m[k]), bound, 1e-12)) << k;
      }
    }
    EXPECT_GT(braking_nodes, 10);  // braking is short: it starts past 93 % of the stroke
    // The samples' speeds integrate to the positions (trapezoid rule, fine grid).
    double x = 0.0;
    for (Eigen::Index k = 0; k + 1 < cycle.size(); ++k) {
      x += 0.5 * (cycle.velocity_m_s[k] + cycle.velocity_m_s[k + 1]) *
           (cycle.time_s[k + 1] - cycle.time_s[k]);
      if (k + 1 == 1000) {
        EXPECT_NEAR(x, stroke, 2e-3 * stroke);
      }
    }
  }
}

TEST(TimeOptimal, RejectsBadRequests) {
  const StageModel stage = ReferenceStage();
  TimeOptimalRequest request;
  request.stroke_m = 0.0;
  EXPECT_EQ(PlanTimeOptimal(stage, request).status().code(), absl::StatusCode::kInvalidArgument);
  request.stroke_m = 0.5;  // past the 0.3 m travel
  EXPECT_EQ(PlanTimeOptimal(stage, request).status().code(), absl::StatusCode::kOutOfRange);
  request.stroke_m = 0.04;
  request.dwell_ms = -1.0;
  const absl::Status dwell = PlanTimeOptimal(stage, request).status();
  EXPECT_EQ(dwell.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(dwell.message().find("dwell_ms"), absl::string_view::npos);
  request.dwell_ms = 0.0;
  request.paper_nodes = 202;
  EXPECT_EQ(PlanTimeOptimal(stage, request).status().code(), absl::StatusCode::kInvalidArgument);
  request.paper_nodes = 200;
  request.envelope.level = TorqueLevel::kRated;
  EXPECT_TRUE(PlanTimeOptimal(stage, request).ok());
}

}  // namespace
}  // namespace shuttle::planner
