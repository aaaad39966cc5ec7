// The full planner's branches, torque bounds and reports.
#include "shuttle/planner/full_planner.h"

#include "gtest/gtest.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

TEST(FullPlanner, FastDesiredProfileFallsBackToTheMaxTrajectory) {
  const StageModel stage = ReferenceStage();
  FixedRateRequest request;
  request.stroke_m = 0.10;
  request.cycle_hz = 3.0;  // 10 cm at 3 Hz needs ~5700 rpm
  const auto plan = PlanFixedRate(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->branch, Branch::kMaxToReal) << plan->branch_reason;
  EXPECT_GT(plan->desired_peak_rpm, plan->max_trajectory_peak_rpm);
  // The result is the max trajectory: stroke D_max(f), back at 0 at rest.
  EXPECT_TRUE(NearRelative(plan->achieved_stroke_m, plan->max_trajectory_stroke_m, 1e-12));
  EXPECT_NEAR(plan->end_position_drift_m, 0.0, 1e-12);
  EXPECT_NEAR(plan->end_velocity_drift_m_s, 0.0, 1e-12);
  // ... and it is the stroke the servo planner gives for this rate.
  const auto servo = PlanStrokeForRate(stage, {3.0, {}});
  ASSERT_TRUE(servo.ok());
  EXPECT_TRUE(NearRelative(plan->achieved_stroke_m, servo->stroke_m, 1e-12));
}

TEST(FullPlanner, SlowProfileIsUntouched) {
  FixedRateRequest request;
  request.stroke_m = 0.01;
  request.cycle_hz = 0.5;
  request.profile.shape = ProfileShape::kQuintic;
  const auto plan = PlanFixedRate(ReferenceStage(), request);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->branch, Branch::kRealTorque);
  EXPECT_EQ(plan->capped_nodes, 0);
  EXPECT_EQ(plan->binding.limit, Limit::kNone);
  EXPECT_TRUE(plan->warnings.empty());
  // Paper stepping of a smooth profile stays close to it.
  EXPECT_NEAR(plan->achieved_stroke_m, 0.01, 2e-4);
}

TEST(FullPlanner, PhysicalModeCapsMotorTorqueOnTheEffectiveCurve) {
  const StageModel stage = ReferenceStage();
  FixedRateRequest request;
  request.options.mode = PlannerMode::kPhysical;
  request.options.nodes = 1000;
  const auto plan = PlanFixedRate(stage, request);
  ASSERT_TRUE(plan.ok());
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  ASSERT_EQ(plan->branch, Branch::kRealTorque);
  for (Eigen::Index k = 0; k < plan->real.size(); ++k) {
    const double w = plan->desired.velocity_m_s[k] / stage.MetresPerRadian();
    const double motor = plan->real.net_torque_n_m[k] + env->FrictionTorque(w);
    EXPECT_LE(std::fabs(motor), env->MotorTorque(w) * (1 + 1e-12)) << "node " << k;
  }
  // Friction helps braking, so fewer nodes bind than with the paper's bound.
  FixedRateRequest paper = request;
  paper.options.mode = PlannerMode::kPaper;
  const auto paper_plan = PlanFixedRate(stage, paper);
  ASSERT_TRUE(paper_plan.ok());
  EXPECT_LE(plan->capped_nodes, paper_plan->capped_nodes);
}

TEST(FullPlanner, ReportsDriftAsAWarning) {
  const auto plan = PlanFixedRate(ReferenceStage(), {});
  ASSERT_TRUE(plan.ok());
  ASSERT_GT(std::fabs(plan->end_position_drift_m), 1e-6);
  bool warned = false;
  for (const std::string& w : plan->warnings) warned |= w.find("not periodic") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace shuttle::planner
