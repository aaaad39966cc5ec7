// Identification end to end: a real shuttled whose virtual plant has more
// inertia and friction than the stage model it plans with (injected by
// config, known to the test only), a real run, Identify on its recorded
// telemetry, then a re-plan with the identified stage executed on the same
// axis. The fit must recover the plant within the stated tolerances and the
// identified model must predict the measured rate better than the model.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "absl/strings/str_join.h"
#include "gtest/gtest.h"
#include "server_process.h"
#include "shared_server_test.h"

namespace shuttle::testing {
namespace {

using std::chrono::system_clock;

// What the plant has beyond the model (config faults), at the motor shaft.
constexpr double kExtraInertiaKgM2 = 0.6e-4;   // [kg m^2] a third above the model's 1.8e-4
constexpr double kExtraCoulombNm = 0.05;       // [N m]
constexpr double kExtraViscousNmSPerRad = 0.002;  // [N m s/rad]

// Tolerances of the fit against the plant (see the closing note of issue 7
// for the values reached): relative on the inertia, absolute on friction.
constexpr double kInertiaTolerance = 0.04;     // [-] reached: +1.7 %
constexpr double kViscousToleranceNmS = 5e-4;  // [N m s/rad] reached: 1e-6
constexpr double kCoulombToleranceNm = 0.015;  // [N m] reached: 0.002

// The axis carries a configured load (the model knows it; the plant too).
constexpr double kAxisLoadKg = 18.1;  // [kg], 40 lb

// The model's plan commands more acceleration than the heavier plant can
// follow, so the axis lags past the default 3,200-count tracking limit and
// trips (as a real drive would); the test rig allows more lag.
constexpr int kTrackingLimitCounts = 20000;

// The drive's RAS smoothing is off on this axis and in its plans (the
// conditions the tolerances above were reached under). With the 3 ms default
// the Coulomb fit is biased by about +0.03 N m: the smoothed ramps are no
// longer trimmed as outliers, and the speed observer's lag through them
// leaks into the sign column (noted on issue 11, not fixed).
constexpr double kRasDelayMs = 0.0;

std::string WriteConfig() {
  const std::string path = ::testing::TempDir() + "shuttle-identify-" +
                           std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "axes:\n  - name: axis0\n    backend: virtual\n    load_kg: "
                      << kAxisLoadKg << "\n    virtual:\n"
                         "      clock: accelerated\n      ras_delay_ms: "
                      << kRasDelayMs << "\n      tracking_limit_counts: " << kTrackingLimitCounts << "\n      faults: {extra_inertia_kg_m2: "
                      << kExtraInertiaKgM2 << ", extra_coulomb_n_m: " << kExtraCoulombNm
                      << ", extra_viscous_n_m_s_per_rad: " << kExtraViscousNmSPerRad << "}\n";
  return path;
}

class IdentifyTest : public SharedServerTest<IdentifyTest> {
 public:
  static std::vector<std::string> ServerArgs() { return {"--config", WriteConfig()}; }

 protected:
  static void Deadline(grpc::ClientContext& ctx, int seconds = 120) {
    SharedServerTest::Deadline(ctx, seconds);
  }

  // Executes a plan request on axis0; returns the summary.
  v1::ExecuteSummary Execute(const v1::PlanRequest& plan, int cycles) {
    v1::ExecuteRequest request;
    *request.mutable_plan() = plan;
    request.set_cycles(cycles);
    // Identify fits raw samples: these runs keep all of theirs.
    request.mutable_record()->set_keep_all_telemetry(true);
    v1::ExecuteSummary summary;
    const grpc::Status status = ExecuteToEnd(*stub_, request, 120, &summary);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return summary;
  }

  static v1::PlanRequest MaxRate(double stroke_m) {
    v1::PlanRequest plan;
    plan.mutable_max_rate()->set_stroke_m(stroke_m);
    plan.mutable_options()->set_ras_delay_ms(kRasDelayMs);  // the axis's
    return plan;
  }
};

TEST_F(IdentifyTest, RecoversThePlantAndReplanningPredictsTheMeasuredRateBetter) {
  v1::StageDescription model;
  {
    grpc::ClientContext ctx;
    Deadline(ctx, 10);
    ASSERT_TRUE(stub_->DescribeStage(&ctx, v1::DescribeStageRequest(), &model).ok());
  }
  const double true_inertia = model.effective_inertia_kg_m2() + kExtraInertiaKgM2;
  const double true_coulomb = model.coulomb_torque_n_m() + kExtraCoulombNm;
  const double true_viscous =
      model.stage().viscous_damping_n_m_s_per_rad() + kExtraViscousNmSPerRad;

  // 1. The max-rate plan of the model, run on the heavier, stickier plant.
  const v1::ExecuteSummary first = Execute(MaxRate(0.04), 10);
  ASSERT_EQ(first.stop_reason(), v1::STOP_REASON_COMPLETED) << first.detail();

  // 2. Identify from its telemetry.
  v1::IdentifyRequest request;
  request.set_run_id(first.run_id());
  v1::IdentifyResponse fit;
  {
    grpc::ClientContext ctx;
    Deadline(ctx, 30);
    const grpc::Status status = stub_->Identify(&ctx, request, &fit);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }
  const double inertia = fit.effective_inertia_kg_m2().value();
  const double viscous = fit.viscous_damping_n_m_s_per_rad().value();
  const double coulomb = fit.coulomb_torque_n_m().value();
  std::printf(
      "plant   I %.4e kg m^2  b %.5f N m s/rad  tau_c %.4f N m\n"
      "model   I %.4e kg m^2  b %.5f N m s/rad  tau_c %.4f N m\n"
      "fit     I %.4e [%.4e, %.4e]  b %.5f [%.5f, %.5f]  tau_c %.4f [%.4f, %.4f]\n"
      "        residual %.4f N m  R^2 %.5f  %d samples (%d trimmed)  condition %.1f\n"
      "errors  I %+.2f %%  b %+.5f N m s/rad  tau_c %+.4f N m\n",
      true_inertia, true_viscous, true_coulomb, fit.model_effective_inertia_kg_m2(),
      fit.model_viscous_damping_n_m_s_per_rad(), fit.model_coulomb_torque_n_m(), inertia,
      fit.effective_inertia_kg_m2().ci95_low(), fit.effective_inertia_kg_m2().ci95_high(),
      viscous, fit.viscous_damping_n_m_s_per_rad().ci95_low(),
      fit.viscous_damping_n_m_s_per_rad().ci95_high(), coulomb,
      fit.coulomb_torque_n_m().ci95_low(), fit.coulomb_torque_n_m().ci95_high(),
      fit.residual_rms_n_m(), fit.r_squared(), fit.samples_used(), fit.samples_trimmed(),
      fit.condition_number(),
      100.0 * (inertia / true_inertia - 1.0), viscous - true_viscous, coulomb - true_coulomb);
  EXPECT_NEAR(inertia / true_inertia, 1.0, kInertiaTolerance);
  EXPECT_NEAR(viscous, true_viscous, kViscousToleranceNmS);
  EXPECT_NEAR(coulomb, true_coulomb, kCoulombToleranceNm);
  EXPECT_GT(fit.r_squared(), 0.9);
  // The model is the one the axis is configured with.
  EXPECT_DOUBLE_EQ(fit.model_effective_inertia_kg_m2(), model.effective_inertia_kg_m2());

  // 3. The run's own settings, predicted with each model, against its measured rate.
  std::printf("run 1 (model's plan): measured %.4f Hz, model predicts %.4f Hz (%+.2f %%), "
              "identified predicts %.4f Hz (%+.2f %%)\n",
              fit.measured_cycle_hz(), fit.model_predicted_cycle_hz(),
              100.0 * fit.model_rate_error(), fit.identified_predicted_cycle_hz(),
              100.0 * fit.identified_rate_error());
  EXPECT_DOUBLE_EQ(fit.measured_cycle_hz(), first.measured_cycle_hz());
  EXPECT_NEAR(fit.model_predicted_cycle_hz(), first.predicted_cycle_hz(), 1e-9);
  EXPECT_LT(std::abs(fit.identified_rate_error()), std::abs(fit.model_rate_error()));
  EXPECT_LT(std::abs(fit.identified_rate_error()), 0.03);
  // The per-move overhead the measured rate implies with the identified
  // mechanics, against the modelled one (the virtual drive runs the model's
  // timing). Reached: 11.5 against 9.1 ms: the identified model's remaining
  // error and the servo's tracking, which the closed form does not model,
  // land in the implied overhead; the bound is 3 ms.
  ASSERT_TRUE(fit.has_identified_per_move_overhead_ms()) << absl::StrJoin(fit.warnings(), "; ");
  std::printf("per-move overhead: %.2f ms implied by the run, %.2f ms modelled\n",
              fit.identified_per_move_overhead_ms(), fit.modelled_per_move_overhead_ms());
  EXPECT_NEAR(fit.identified_per_move_overhead_ms(), fit.modelled_per_move_overhead_ms(), 3.0);

  // 4. Re-plan with the identified stage and run that plan on the same axis.
  v1::PlanRequest replan = MaxRate(0.04);
  *replan.mutable_stage() = fit.identified_stage();
  replan.set_omit_trajectory(true);
  v1::PlanResponse planned;
  {
    grpc::ClientContext ctx;
    Deadline(ctx, 10);
    const grpc::Status status = stub_->Plan(&ctx, replan, &planned);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }
  EXPECT_NEAR(planned.effective_inertia_kg_m2(), inertia, 1e-15);
  const v1::ExecuteSummary second = Execute(replan, 10);
  ASSERT_EQ(second.stop_reason(), v1::STOP_REASON_COMPLETED) << second.detail();
  // Execute predicts with the plan's (identified) stage, as Plan did.
  EXPECT_NEAR(second.predicted_cycle_hz(), planned.predicted_cycle_hz(), 1e-9);
  const double replanned_error = second.measured_cycle_hz() / planned.predicted_cycle_hz() - 1.0;
  std::printf("run 2 (identified plan, %.0f rpm/s): measured %.4f Hz, predicted %.4f Hz "
              "(%+.2f %%); the model's plan mispredicted by %+.2f %%\n",
              planned.vendor_settings().acc_limit_rpm_s(), second.measured_cycle_hz(),
              planned.predicted_cycle_hz(), 100.0 * replanned_error,
              100.0 * first.rate_error());
  EXPECT_LT(std::abs(replanned_error), std::abs(first.rate_error()));
  EXPECT_LT(std::abs(replanned_error), 0.03);
}

// A wide window on a long run would hold a server thread for long: refused
// by its cost (samples times window), naming the window.
TEST_F(IdentifyTest, AWindowTooCostlyForTheRunIsRefused) {
  const v1::ExecuteSummary run = Execute(MaxRate(0.1), 150);  // about 125 s: 125,000 samples
  ASSERT_EQ(run.stop_reason(), v1::STOP_REASON_COMPLETED) << run.detail();
  ASSERT_GT(run.telemetry_samples(), 100'000);
  v1::IdentifyRequest request;
  request.set_run_id(run.run_id());
  request.set_half_window(1000);
  grpc::ClientContext ctx;
  Deadline(ctx, 30);
  v1::IdentifyResponse response;
  const grpc::Status status = stub_->Identify(&ctx, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(BadRequestField(status), "half_window") << status.error_message();
}

// Execute and executed Sweep points predict with the axis's stage, its
// configured load included, and Identify compares against that same model.
TEST_F(IdentifyTest, PredictionsUseTheAxisStageWithItsLoad) {
  v1::PlanRequest plan = MaxRate(0.03);
  plan.mutable_stage()->set_load_kg(kAxisLoadKg);
  // A Plan names no axis: it is told the axis's tracking limit, which an
  // Execute on the axis takes by itself.
  plan.mutable_options()->set_tracking_limit_counts(kTrackingLimitCounts);
  v1::PlanResponse planned;
  {
    grpc::ClientContext ctx;
    Deadline(ctx, 10);
    ASSERT_TRUE(stub_->Plan(&ctx, plan, &planned).ok());
  }
  const v1::ExecuteSummary run = Execute(MaxRate(0.03), 3);
  ASSERT_EQ(run.stop_reason(), v1::STOP_REASON_COMPLETED) << run.detail();
  // Execute runs the plan's recommendation.
  EXPECT_NEAR(run.predicted_cycle_hz(), planned.recommendation().predicted_cycle_hz(), 1e-9);

  v1::SweepRequest sweep;
  sweep.add_strokes_m(0.03);
  sweep.set_execute(true);
  sweep.set_cycles(3);
  sweep.set_paper_columns_only(true);
  v1::SweepPoint point;
  {
    grpc::ClientContext ctx;
    Deadline(ctx);
    auto reader = stub_->Sweep(&ctx, sweep);
    v1::SweepEvent e;
    while (reader->Read(&e)) {
      for (const v1::SweepPoint& p : PointsOf(e)) point = p;
    }
    ASSERT_TRUE(reader->Finish().ok());
  }
  ASSERT_TRUE(point.executed()) << point.error();
  EXPECT_DOUBLE_EQ(point.load_kg(), kAxisLoadKg);
  EXPECT_NEAR(point.predicted_cycle_hz(), planned.recommendation().predicted_cycle_hz(), 1e-9);
  v1::IdentifyRequest request;
  request.set_run_id(point.run_id());
  v1::IdentifyResponse fit;
  grpc::ClientContext ctx;
  Deadline(ctx, 30);
  const grpc::Status status = stub_->Identify(&ctx, request, &fit);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_NEAR(fit.model_predicted_cycle_hz(), point.predicted_cycle_hz(), 1e-9);
  EXPECT_DOUBLE_EQ(fit.measured_cycle_hz(), point.measured_cycle_hz());
  EXPECT_EQ(fit.warnings_size(), 0);
}

TEST_F(IdentifyTest, BadRequestsNameTheFieldAndLeaveTheAxisReady) {
  const auto identify = [&](const v1::IdentifyRequest& request) {
    grpc::ClientContext ctx;
    Deadline(ctx, 10);
    v1::IdentifyResponse response;
    return stub_->Identify(&ctx, request, &response);
  };
  v1::IdentifyRequest request;
  grpc::Status status = identify(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(BadRequestField(status), "run_id");

  request.set_run_id("00000000000000000000000000000000");
  status = identify(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND) << status.error_message();
  request.set_outlier_sigma(0.5);  // bad options are refused before the run is looked up
  status = identify(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(BadRequestField(status), "outlier_sigma") << status.error_message();
  request.clear_outlier_sigma();

  const v1::ExecuteSummary run = Execute(MaxRate(0.02), 2);
  ASSERT_EQ(run.stop_reason(), v1::STOP_REASON_COMPLETED);
  request.set_run_id(run.run_id());
  request.set_half_window(1);
  status = identify(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(BadRequestField(status), "half_window") << status.error_message();
  // A run too short for the window cannot be fitted (and says so).
  request.set_half_window(1000);
  status = identify(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << status.error_message();
  request.set_half_window(0);
  request.set_min_speed_fraction(std::nan(""));
  status = identify(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(BadRequestField(status), "min_speed_fraction") << status.error_message();

  v1::StageDescription after;
  grpc::ClientContext ctx;
  Deadline(ctx, 10);
  ASSERT_TRUE(stub_->DescribeStage(&ctx, v1::DescribeStageRequest(), &after).ok());
  EXPECT_EQ(after.axis_state(), v1::AXIS_STATE_READY);
  EXPECT_FALSE(after.busy());
}

}  // namespace
}  // namespace shuttle::testing
