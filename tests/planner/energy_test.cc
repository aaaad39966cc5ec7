// Energy per cycle: hand-computed sinusoids, the reference 4 cm max-rate
// plans, errors.
#include "shuttle/planner/energy.h"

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

// w = W sin(2 pi t / T): net torque I w', motor torque I w' + b w.
SampledTrajectory SinusoidCycle(double inertia, double b, double w_amp, double period, int nodes) {
  SampledTrajectory c;
  c.Resize(nodes + 1);
  const double wf = kTwoPi / period;
  for (int k = 0; k <= nodes; ++k) {
    const double t = period * k / nodes;
    const double w = w_amp * std::sin(wf * t);
    c.time_s[k] = t;
    c.position_m[k] = c.velocity_m_s[k] = c.acceleration_m_s2[k] = 0.0;
    c.net_torque_n_m[k] = inertia * w_amp * wf * std::cos(wf * t);
    c.motor_torque_n_m[k] = c.net_torque_n_m[k] + b * w;
    c.speed_rpm[k] = RadPerSToRpm(w);
  }
  return c;
}

TEST(Energy, FrictionlessSinusoidReturnsAllItsKineticEnergy) {
  // The motor brings I W^2 / 2 of kinetic energy in twice a cycle and takes it back twice.
  const double inertia = 1.8e-4, w_amp = 200.0;
  const SampledTrajectory c = SinusoidCycle(inertia, 0.0, w_amp, 0.5, 4000);
  EnergyOptions options;
  options.regen_efficiency = 1.0;
  options.motor_constant_n_m_per_sqrt_w = 1e6;  // no copper loss to speak of
  const auto e = ComputeCycleEnergy(c, options);
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_TRUE(NearRelative(e->motoring_work_j, inertia * w_amp * w_amp, 1e-6));
  EXPECT_TRUE(NearRelative(e->regenerated_work_j, inertia * w_amp * w_amp, 1e-6));
  EXPECT_NEAR(e->net_mechanical_work_j, 0.0, 1e-12);
  EXPECT_NEAR(e->friction_work_j, 0.0, 1e-15);
  EXPECT_TRUE(NearRelative(e->mechanical_regen_share, 1.0, 1e-9));
  EXPECT_TRUE(NearRelative(e->regenerated_share, 1.0, 1e-6));
}

TEST(Energy, ViscousSinusoidByHand) {
  // Net work = friction work = b W^2 T / 2; copper loss =
  // (I^2 W^2 wf^2 + b^2 W^2) T / (2 Km^2). With regen efficiency eta the
  // bus gets eta of what flows back.
  const double inertia = 1.8e-4, b = 0.01, w_amp = 200.0, period = 0.5, km = 0.2;
  const double wf = kTwoPi / period;
  const SampledTrajectory c = SinusoidCycle(inertia, b, w_amp, period, 4000);
  EnergyOptions options;
  options.motor_constant_n_m_per_sqrt_w = km;
  options.regen_efficiency = 0.5;
  const auto e = ComputeCycleEnergy(c, options);
  ASSERT_TRUE(e.ok());
  const double friction = b * w_amp * w_amp * period / 2.0;
  EXPECT_TRUE(NearRelative(e->friction_work_j, friction, 1e-12));
  EXPECT_TRUE(NearRelative(e->net_mechanical_work_j, friction, 1e-6));
  const double copper = (inertia * inertia * w_amp * w_amp * wf * wf + b * b * w_amp * w_amp) *
                        period / (2.0 * km * km);
  EXPECT_TRUE(NearRelative(e->copper_loss_j, copper, 1e-12));
  // Drawn minus returned (before eta) is the integral of P_e: net work plus copper loss.
  const double returned_raw = e->electrical_returned_j / options.regen_efficiency;
  EXPECT_TRUE(NearRelative(e->electrical_input_j - returned_raw, friction + copper, 1e-6));
  EXPECT_TRUE(
      NearRelative(e->regenerated_share, e->electrical_returned_j / e->electrical_input_j, 1e-15));
  EXPECT_GT(e->regenerated_share, 0.0);
  EXPECT_LT(e->mechanical_regen_share, 1.0);
  EXPECT_TRUE(NearRelative(e->mean_electrical_power_w, e->net_electrical_j / period, 1e-15));
}

TEST(Energy, ReferenceFourCmMaxRatePlans) {
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  const double r = stage.MetresPerRadian();
  const auto report = [](const char* name, double hz, const CycleEnergy& e) {
    std::cout << absl::StrFormat(
        "4 cm %s (%.4f Hz): shaft motoring %.3f J, regenerated %.3f J (%.1f %%), friction "
        "%.3f J; copper %.3f J; electrical in %.3f J, back %.3f J (share %.1f %%), net %.3f J "
        "= %.1f W mean (Km 0.2 N m/sqrt W, eta 0.8)\n",
        name, hz, e.motoring_work_j, e.regenerated_work_j, 100 * e.mechanical_regen_share,
        e.friction_work_j, e.copper_loss_j, e.electrical_input_j, e.electrical_returned_j,
        100 * e.regenerated_share, e.net_electrical_j, e.mean_electrical_power_w);
  };
  for (PlannerMode mode : {PlannerMode::kPaper, PlannerMode::kPhysical}) {
    ServoOptions options;
    options.planner.mode = mode;
    options.planner.nodes = mode == PlannerMode::kPaper ? 200 : 4000;
    const auto plan = PlanMaxRate(stage, {0.04, options});
    ASSERT_TRUE(plan.ok());
    SampledTrajectory cycle;
    SampleMaxTrajectory(*env, r, plan->cycle_hz, options.planner, cycle);
    const auto e = ComputeCycleEnergy(cycle);
    ASSERT_TRUE(e.ok()) << e.status();
    report(PlannerModeName(mode), plan->cycle_hz, *e);
    EXPECT_GT(e->regenerated_work_j, 0.0);
    EXPECT_LT(e->regenerated_work_j, e->motoring_work_j);
    if (mode == PlannerMode::kPhysical) {
      // A closed cycle: the net shaft work is what friction took (fine samples).
      EXPECT_TRUE(NearRelative(e->net_mechanical_work_j, e->friction_work_j, 1e-3));
    }
  }
  SampledTrajectory cycle;
  SampleTimeOptimalCycle(*env, r, 0.04 / r, 0.0, 4000, cycle);
  const auto e = ComputeCycleEnergy(cycle);
  ASSERT_TRUE(e.ok());
  report("time optimal", 1.0 / cycle.time_s[cycle.size() - 1], *e);
  EXPECT_TRUE(NearRelative(e->net_mechanical_work_j, e->friction_work_j, 1e-3));
}

TEST(Energy, RejectsBadOptions) {
  const SampledTrajectory c = SinusoidCycle(1e-4, 0.0, 1.0, 1.0, 8);
  EXPECT_EQ(ComputeCycleEnergy(c, {0.0, 0.5}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ComputeCycleEnergy(c, {0.2, 1.5}).status().code(), absl::StatusCode::kInvalidArgument);
  SampledTrajectory short_cycle = c;
  short_cycle.Resize(1);
  EXPECT_EQ(ComputeCycleEnergy(short_cycle).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace shuttle::planner
