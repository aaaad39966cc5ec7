// The plan's reports end to end against a real shuttled
// (accelerated virtual clock): what Plan and Sweep carry beside their
// results, that the feasible settings really are followed on the stage, and
// that bad report options are refused naming the field.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "gtest/gtest.h"
#include "server_process.h"
#include "shared_server_test.h"

namespace shuttle::testing {
namespace {

using std::chrono::system_clock;

class PlanReportsTest : public SharedServerTest<PlanReportsTest> {
 protected:
  static v1::PlanRequest MaxRate(double stroke_m) {
    v1::PlanRequest r;
    r.mutable_max_rate()->set_stroke_m(stroke_m);
    r.set_omit_trajectory(true);
    return r;
  }
};

TEST_F(PlanReportsTest, MaxRatePlanCarriesEveryReport) {
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(MaxRate(0.04), &plan).ok());
  ASSERT_TRUE(plan.has_time_optimal());
  const v1::TimeOptimal& t = plan.time_optimal();
  EXPECT_GE(t.cycle_hz(), t.symmetric_cycle_hz());
  EXPECT_GT(t.paper_method_cycle_hz(), 0.0);
  EXPECT_NEAR(t.gain_over_symmetric(), t.cycle_hz() / t.symmetric_cycle_hz() - 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.stroke_m(), 0.04);
  EXPECT_NE(t.binding().limit(), v1::LIMIT_UNSPECIFIED);

  ASSERT_TRUE(plan.has_feasible_settings());
  const v1::FeasibleSettings& f = plan.feasible_settings();
  EXPECT_LT(f.cycle_hz(), f.time_optimal_cycle_hz());
  EXPECT_GT(f.shortfall(), 0.0);
  EXPECT_LT(f.shortfall(), 1.0);
  EXPECT_EQ(f.vendor_settings().distance_counts(), plan.vendor_settings().distance_counts());

  // The paper's settings ask for the standstill acceleration at every speed:
  // the envelope cannot follow them, and the report says from where.
  ASSERT_TRUE(plan.has_followability());
  EXPECT_FALSE(plan.followability().followable());
  EXPECT_LT(plan.followability().acceleration_margin_rpm_s(), 0.0);

  ASSERT_TRUE(plan.has_thermal());
  EXPECT_FALSE(plan.thermal().continuous());  // peak torque all the time
  EXPECT_GT(plan.thermal().rms_torque_n_m(), plan.thermal().rated_torque_n_m());
  EXPECT_GT(plan.thermal().time_allowed_s(), 0.0);
  EXPECT_EQ(plan.thermal().binding().limit(), v1::LIMIT_THERMAL);
  ASSERT_TRUE(plan.has_energy());
  EXPECT_GT(plan.energy().motoring_work_j(), 0.0);
  EXPECT_GE(plan.energy().regenerated_share(), 0.0);
  EXPECT_LE(plan.energy().regenerated_share(), 1.0);
}

TEST_F(PlanReportsTest, FixedRatePlanCarriesThePeriodicAlternative) {
  v1::PlanRequest r;
  r.mutable_fixed_rate()->set_stroke_m(0.04);
  r.mutable_fixed_rate()->set_cycle_hz(2.0);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(r, &plan).ok());
  ASSERT_TRUE(plan.has_periodic());
  EXPECT_GT(plan.periodic().stroke_m(), 0.0);
  EXPECT_LE(plan.periodic().stroke_m(), plan.max_trajectory_stroke_m());
  EXPECT_DOUBLE_EQ(plan.periodic().cycle_hz(), 2.0);
  // Exactly periodic: the sampled cycle ends where it starts.
  const v1::Trajectory& p = plan.periodic().trajectory();
  ASSERT_GT(p.position_m_size(), 2);
  EXPECT_NEAR(p.position_m(p.position_m_size() - 1), p.position_m(0), 1e-12);
  EXPECT_TRUE(plan.has_thermal());
  EXPECT_TRUE(plan.has_energy());
}

// The feasible settings are the ones the motor follows exactly: run on the
// stage, the measured rate matches their prediction closely.
TEST_F(PlanReportsTest, FeasibleSettingsAreFollowedOnTheStage) {
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(MaxRate(0.04), &plan).ok());
  const v1::VendorSettings feasible = plan.feasible_settings().vendor_settings();

  v1::PlanRequest predict;
  *predict.mutable_predict()->mutable_vendor_settings() = feasible;
  v1::PlanResponse check;
  ASSERT_TRUE(Plan(predict, &check).ok());
  ASSERT_TRUE(check.has_followability());
  EXPECT_TRUE(check.followability().followable());
  EXPECT_GE(check.followability().acceleration_margin_rpm_s(), 0.0);

  v1::ExecuteRequest run;
  *run.mutable_vendor_settings() = feasible;
  run.set_cycles(6);
  v1::ExecuteSummary summary;
  ASSERT_TRUE(ExecuteToEnd(*stub_, run, 60, &summary).ok());
  ASSERT_EQ(summary.stop_reason(), v1::STOP_REASON_COMPLETED) << summary.detail();
  std::printf("feasible settings %.1f rpm, %.0f rpm/s: measured %.4f Hz, predicted %.4f Hz "
              "(%+.3f %%), commanded trapezoid %.4f Hz\n",
              feasible.vel_limit_rpm(), feasible.acc_limit_rpm_s(), summary.measured_cycle_hz(),
              summary.predicted_cycle_hz(), 100.0 * summary.rate_error(),
              plan.feasible_settings().cycle_hz());
  EXPECT_NEAR(summary.rate_error(), 0.0, 0.01);
}

// Nothing the stage runs beats the time-optimal stroke: the measured rate of
// the paper's settings stays below the time-optimal rate for the same stroke
// and dwell (the bound is the physics of the plant, checked on a simulation
// that never calls the planner).
TEST_F(PlanReportsTest, NoMeasuredRateBeatsTheTimeOptimalRate) {
  for (const double stroke_m : {0.015, 0.04, 0.1}) {
    v1::PlanResponse plan;
    ASSERT_TRUE(Plan(MaxRate(stroke_m), &plan).ok());
    v1::ExecuteRequest run;
    *run.mutable_vendor_settings() = plan.vendor_settings();
    run.set_cycles(4);
    v1::ExecuteSummary summary;
    ASSERT_TRUE(ExecuteToEnd(*stub_, run, 60, &summary).ok());
    ASSERT_EQ(summary.stop_reason(), v1::STOP_REASON_COMPLETED) << summary.detail();
    std::printf("%.1f cm: measured %.4f Hz, time-optimal %.4f Hz (%.2f %% below it)\n",
                100.0 * stroke_m, summary.measured_cycle_hz(), plan.time_optimal().cycle_hz(),
                100.0 * (1.0 - summary.measured_cycle_hz() / plan.time_optimal().cycle_hz()));
    EXPECT_LT(summary.measured_cycle_hz(), plan.time_optimal().cycle_hz());
  }
}

TEST_F(PlanReportsTest, SweepColumnsAndPaperColumnsOnly) {
  for (const bool paper_only : {false, true}) {
    v1::SweepRequest request;
    for (double s : {0.015, 0.04, 0.1}) request.add_strokes_m(s);
    request.set_paper_columns_only(paper_only);
    grpc::ClientContext ctx;
    ctx.set_deadline(system_clock::now() + std::chrono::seconds(30));
    auto reader = stub_->Sweep(&ctx, request);
    v1::SweepEvent e;
    int points = 0;
    double last_time_optimal = 1e9;
    std::vector<v1::SweepPoint> all;
    while (reader->Read(&e)) {
      for (const v1::SweepPoint& p : PointsOf(e)) all.push_back(p);
    }
    for (const v1::SweepPoint& p : all) {
      ASSERT_TRUE(p.error().empty()) << p.error();
      ++points;
      if (paper_only) {
        EXPECT_EQ(p.time_optimal_cycle_hz(), 0.0);
        EXPECT_EQ(p.rms_torque_n_m(), 0.0);
        continue;
      }
      EXPECT_GE(p.time_optimal_cycle_hz(), p.symmetric_cycle_hz());
      EXPECT_LT(p.feasible_cycle_hz(), p.time_optimal_cycle_hz());
      EXPECT_GT(p.paper_method_cycle_hz(), 0.0);
      EXPECT_GT(p.rms_torque_n_m(), 0.0);
      EXPECT_GT(p.energy_per_cycle_j(), 0.0);
      EXPECT_GT(p.feasible_settings().acc_limit_rpm_s(), 0.0);
      EXPECT_LT(p.time_optimal_cycle_hz(), last_time_optimal);  // longer strokes, lower rates
      last_time_optimal = p.time_optimal_cycle_hz();
    }
    ASSERT_TRUE(reader->Finish().ok());
    EXPECT_EQ(points, 3);
  }
}

TEST_F(PlanReportsTest, BadReportOptionsNameTheField) {
  struct Case {
    void (*set)(v1::PlanRequest&);
    const char* field;
  };
  const Case cases[] = {
      {[](v1::PlanRequest& r) { r.mutable_options()->set_thermal_time_constant_s(0.0); },
       "options.thermal_time_constant_s"},
      {[](v1::PlanRequest& r) { r.mutable_options()->set_regen_efficiency(1.5); },
       "options.regen_efficiency"},
      {[](v1::PlanRequest& r) { r.mutable_options()->set_motor_constant_n_m_per_sqrt_w(-1.0); },
       "options.motor_constant_n_m_per_sqrt_w"},
      {[](v1::PlanRequest& r) { r.mutable_stage()->set_effective_inertia_kg_m2(-1e-4); },
       "stage.effective_inertia_kg_m2"},
      {[](v1::PlanRequest& r) { r.mutable_stage()->set_coulomb_torque_n_m(std::nan("")); },
       "stage.coulomb_torque_n_m"},
  };
  for (const Case& c : cases) {
    v1::PlanRequest r = MaxRate(0.04);
    c.set(r);
    v1::PlanResponse response;
    const grpc::Status status = Plan(r, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.field;
    EXPECT_EQ(BadRequestField(status), c.field) << status.error_message();
  }
}

TEST_F(PlanReportsTest, ASweepWithBadReportOptionsFailsAsAWhole) {
  v1::SweepRequest request;
  request.add_strokes_m(0.04);
  request.mutable_options()->set_regen_efficiency(1.5);
  request.set_paper_columns_only(true);  // refused all the same: the request is wrong
  grpc::ClientContext ctx;
  ctx.set_deadline(system_clock::now() + std::chrono::seconds(30));
  auto reader = stub_->Sweep(&ctx, request);
  v1::SweepEvent e;
  int points = 0;
  while (reader->Read(&e)) ++points;
  const grpc::Status status = reader->Finish();
  EXPECT_EQ(points, 0);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(BadRequestField(status), "options.regen_efficiency") << status.error_message();
}

// Beside a prediction, the time-optimal and feasible rates carry the
// predicted settings' own dwell, not the options' default.
TEST_F(PlanReportsTest, PredictReportsUseTheSettingsOwnDwell) {
  v1::PlanResponse max_rate;
  ASSERT_TRUE(Plan(MaxRate(0.04), &max_rate).ok());
  v1::PlanRequest predict;
  v1::VendorSettings* vs = predict.mutable_predict()->mutable_vendor_settings();
  *vs = max_rate.vendor_settings();
  vs->set_dwell_ms(50.0);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(predict, &plan).ok());
  const v1::TimeOptimal& t = plan.time_optimal();
  EXPECT_NEAR(t.cycle_hz(), 1.0 / (2.0 * (t.move_time_s() + 0.050)), 1e-9);
  EXPECT_DOUBLE_EQ(plan.feasible_settings().vendor_settings().dwell_ms(), 50.0);
  EXPECT_LT(t.cycle_hz(), max_rate.time_optimal().cycle_hz());
}

// A measured inertia replaces the geometry's and moves the plan.
TEST_F(PlanReportsTest, MeasuredStageValuesReplaceTheModels) {
  v1::PlanResponse model;
  ASSERT_TRUE(Plan(MaxRate(0.04), &model).ok());
  v1::PlanRequest heavier = MaxRate(0.04);
  heavier.mutable_stage()->set_effective_inertia_kg_m2(2.0 * model.effective_inertia_kg_m2());
  heavier.mutable_stage()->set_coulomb_torque_n_m(0.05);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(heavier, &plan).ok());
  EXPECT_DOUBLE_EQ(plan.effective_inertia_kg_m2(), 2.0 * model.effective_inertia_kg_m2());
  EXPECT_LT(plan.cycle_hz(), model.cycle_hz());
  EXPECT_LT(plan.vendor_settings().acc_limit_rpm_s(), model.vendor_settings().acc_limit_rpm_s());
}

}  // namespace
}  // namespace shuttle::testing
