// The thermal check: hand-computed RMS and allowed times, the reference
// 4 cm max-rate plans, errors.
#include "shuttle/planner/thermal.h"

#include <cmath>
#include <iostream>

#include "absl/strings/str_format.h"
#include "gtest/gtest.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/units.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

// A cycle of `nodes` + 1 samples over `period` with torque(t) and rpm(t).
template <typename Torque, typename Rpm>
SampledTrajectory MakeCycle(double period, int nodes, Torque torque, Rpm rpm) {
  SampledTrajectory c;
  c.Resize(nodes + 1);
  for (int k = 0; k <= nodes; ++k) {
    const double t = period * k / nodes;
    c.time_s[k] = t;
    c.position_m[k] = c.velocity_m_s[k] = c.acceleration_m_s2[k] = 0.0;
    c.motor_torque_n_m[k] = c.net_torque_n_m[k] = torque(t);
    c.speed_rpm[k] = rpm(t);
  }
  return c;
}

TEST(Thermal, ConstantOverloadByHand) {
  // Rated 2.2 N m at standstill (the reference estimate); 4.4 N m is twice
  // that: load 4, t = -600 ln(1 - 1/4) = 172.6 s.
  const MotorModel motor = ReferenceStage().motor;
  const SampledTrajectory c = MakeCycle(
      0.5, 10, [](double) { return 4.4; }, [](double) { return 0.0; });
  const auto check = CheckThermal(motor, c);
  ASSERT_TRUE(check.ok()) << check.status();
  EXPECT_TRUE(NearRelative(check->rms_torque_n_m, 4.4, 1e-14));
  EXPECT_TRUE(NearRelative(check->rated_torque_n_m, 2.2, 1e-14));
  EXPECT_TRUE(NearRelative(check->thermal_load, 4.0, 1e-13));
  EXPECT_FALSE(check->continuous);
  EXPECT_TRUE(NearRelative(check->time_allowed_s, -600.0 * std::log(0.75), 1e-12));
  EXPECT_EQ(check->binding.limit, Limit::kThermal);
  // A tenfold time constant allows ten times as long.
  const auto slow = CheckThermal(motor, c, {6000.0});
  ASSERT_TRUE(slow.ok());
  EXPECT_TRUE(NearRelative(slow->time_allowed_s, 10 * check->time_allowed_s, 1e-12));
}

TEST(Thermal, SinusoidalCycleUsesRmsTorqueAtRmsSpeed) {
  // T = A sin, rpm = S cos over a cycle: RMS A / sqrt 2 and S / sqrt 2
  // (the trapezoid rule is exact for them on a full period).
  const MotorModel motor = ReferenceStage().motor;
  const double a = 2.0, s = 1414.2135623730951;  // RMS speed 1000 rpm: rated 2.1 N m
  const SampledTrajectory c = MakeCycle(
      0.25, 400, [&](double t) { return a * std::sin(kTwoPi * 4 * t); },
      [&](double t) { return s * std::cos(kTwoPi * 4 * t); });
  const auto check = CheckThermal(motor, c);
  ASSERT_TRUE(check.ok());
  EXPECT_TRUE(NearRelative(check->rms_torque_n_m, a / std::sqrt(2.0), 1e-12));
  EXPECT_TRUE(NearRelative(check->rms_speed_rpm, 1000.0, 1e-12));
  EXPECT_TRUE(NearRelative(check->rated_torque_n_m, 2.1, 1e-12));
  EXPECT_TRUE(check->continuous);
  EXPECT_TRUE(std::isinf(check->time_allowed_s));
  EXPECT_EQ(check->binding.limit, Limit::kNone);
  EXPECT_TRUE(NearRelative(check->peak_torque_n_m, a, 1e-12));
}

TEST(Thermal, ReferenceFourCmMaxRatePlans) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  const double r = stage.MetresPerRadian();
  for (PlannerMode mode : {PlannerMode::kPaper, PlannerMode::kPhysical}) {
    ServoOptions options;
    options.planner.mode = mode;
    const auto plan = PlanMaxRate(stage, {0.04, options});
    ASSERT_TRUE(plan.ok());
    SampledTrajectory cycle;
    SampleMaxTrajectory(*env, r, plan->cycle_hz, options.planner, cycle);
    const auto check = CheckThermal(stage.motor, cycle);
    ASSERT_TRUE(check.ok()) << check.status();
    // The max trajectory runs at peak torque all the time: not continuous.
    EXPECT_FALSE(check->continuous);
    EXPECT_GT(check->time_allowed_s, 0.0);
    EXPECT_LT(check->time_allowed_s, 600.0);
    std::cout << absl::StrFormat(
        "4 cm max rate (%s, %.4f Hz): RMS %.3f N m at RMS %.0f rpm vs rated %.3f N m, load "
        "%.3f, %s, allowed %.1f s from cold (tau 600 s)\n",
        PlannerModeName(mode), plan->cycle_hz, check->rms_torque_n_m, check->rms_speed_rpm,
        check->rated_torque_n_m, check->thermal_load,
        check->continuous ? "continuous" : "NOT continuous", check->time_allowed_s);
  }
  SampledTrajectory cycle;
  SampleTimeOptimalCycle(*env, r, 0.04 / r, 0.0, 2000, cycle);
  const auto check = CheckThermal(stage.motor, cycle);
  ASSERT_TRUE(check.ok());
  std::cout << absl::StrFormat(
      "4 cm time optimal (%.4f Hz): RMS %.3f N m at RMS %.0f rpm vs rated %.3f N m, load %.3f, "
      "allowed %.1f s\n",
      1.0 / cycle.time_s[cycle.size() - 1], check->rms_torque_n_m, check->rms_speed_rpm,
      check->rated_torque_n_m, check->thermal_load, check->time_allowed_s);
  EXPECT_FALSE(check->continuous);
}

TEST(Thermal, RejectsWhatCannotBeChecked) {
  MotorModel motor = ReferenceStage().motor;
  SampledTrajectory c = MakeCycle(
      1.0, 4, [](double) { return 1.0; }, [](double) { return 0.0; });
  EXPECT_EQ(CheckThermal(motor, c, {0.0}).status().code(), absl::StatusCode::kInvalidArgument);
  c.time_s[2] = c.time_s[1];
  EXPECT_EQ(CheckThermal(motor, c).status().code(), absl::StatusCode::kInvalidArgument);
  c = MakeCycle(
      1.0, 4, [](double) { return 1.0; }, [](double) { return 0.0; });
  c.speed_rpm.resize(3);
  EXPECT_EQ(CheckThermal(motor, c).status().code(), absl::StatusCode::kInvalidArgument);
  c = MakeCycle(
      1.0, 4, [](double) { return 1.0; }, [](double) { return 0.0; });
  motor.rated.points.clear();
  EXPECT_EQ(CheckThermal(motor, c).status().code(), absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace shuttle::planner
