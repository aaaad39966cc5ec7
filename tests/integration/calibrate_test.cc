// Calibration (issue 11, item 3) over real gRPC: one measured rate on the
// virtual stage, whose drive adds a delay the prediction does not know,
// re-anchors the per-move overhead; the bound refuses the impossible; a
// saved calibration is described and used by the next Execute.
#include <cmath>
#include <cstdio>
#include <string>

#include "gtest/gtest.h"
#include "server_process.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::testing {
namespace {

// [ms] The delay the virtual drive adds after Move Done: the "unknown"
// overhead (DescribeStage.drive_timing does not carry it, so the
// prediction leaves it out).
constexpr double kInjectedDelayMs = 7.0;

std::string Config() {
  return WriteTempConfig(
      "axes:\n  - name: axis0\n    backend: virtual\n    virtual:\n"
      "      clock: accelerated\n      move_done_delay_ms: " +
      std::to_string(kInjectedDelayMs) + "\n");
}

// Settings the envelope follows (no lag): the drive's own timing is then
// all that separates the measured rate from the trapezoid's.
v1::VendorSettings Followed() {
  v1::VendorSettings v;
  v.set_distance_counts(25600);  // 2 cm
  v.set_vel_limit_rpm(1000);
  v.set_acc_limit_rpm_s(20000);
  v.set_dwell_ms(1);
  return v;
}

v1::ExecuteSummary RunFiveCycles(v1::Motion::Stub& stub, const v1::VendorSettings& settings) {
  v1::ExecuteRequest r;
  *r.mutable_vendor_settings() = settings;
  r.set_cycles(5);
  v1::ExecuteSummary summary;
  const grpc::Status s = ExecuteToEnd(stub, r, 60, &summary);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(summary.stop_reason(), v1::STOP_REASON_COMPLETED) << summary.detail();
  return summary;
}

grpc::Status Calibrate(v1::Motion::Stub& stub, const v1::CalibrateRequest& request,
                       v1::CalibrateResponse* response) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  return stub.Calibrate(&ctx, request, response);
}

TEST(Calibrate, RecoversAnInjectedOverheadAndTheNextExecutePredictsWithIt) {
  ServerProcess server({"--config", Config()});
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();

  const v1::ExecuteSummary first = RunFiveCycles(*stub, Followed());
  ASSERT_GT(first.measured_cycle_hz(), 0.0);
  // The prediction misses the injected delay: the measured rate is lower.
  EXPECT_LT(first.measured_cycle_hz(), first.predicted_cycle_hz() * 0.99);

  v1::CalibrateRequest request;
  request.set_axis("axis0");
  *request.mutable_vendor_settings() = Followed();
  request.set_measured_cycle_hz(first.measured_cycle_hz());
  request.set_save(true);
  v1::CalibrateResponse fit;
  const grpc::Status s = Calibrate(*stub, request, &fit);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const double recovered_ms = fit.per_move_overhead_ms() - fit.modelled_overhead_ms();
  std::printf("calibration: overhead %.3f ms (modelled %.3f ms): recovered %.3f ms of the %.1f "
              "ms injected\n",
              fit.per_move_overhead_ms(), fit.modelled_overhead_ms(), recovered_ms,
              kInjectedDelayMs);
  EXPECT_NEAR(recovered_ms, kInjectedDelayMs, 0.5);
  ASSERT_EQ(fit.predictions_size(), 7);  // the reference strokes
  for (const v1::StrokePrediction& p : fit.predictions()) {
    EXPECT_LT(p.predicted_cycle_hz(), p.modelled_cycle_hz()) << p.stroke_m();
  }
  EXPECT_FALSE(fit.saved().created_at().empty());

  // Described, with its date and source.
  v1::StageDescription d;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->DescribeStage(&ctx, v1::DescribeStageRequest(), &d).ok());
  }
  EXPECT_DOUBLE_EQ(d.calibration().per_move_overhead_ms(), fit.per_move_overhead_ms());
  EXPECT_EQ(d.calibration().created_at(), fit.saved().created_at());
  EXPECT_NE(d.calibration().source().find("measured rate"), std::string::npos);

  // The next Execute on the axis predicts with it: another stroke of the
  // same family now agrees with what it measures.
  v1::VendorSettings longer = Followed();
  longer.set_distance_counts(64000);  // 5 cm
  const v1::ExecuteSummary second = RunFiveCycles(*stub, longer);
  // (Followed settings: the same modelled overhead, plus the correction.)
  EXPECT_NEAR(second.per_move_overhead_ms(), fit.per_move_overhead_ms(), 1e-9);
  EXPECT_NEAR(fit.overhead_correction_ms(), recovered_ms, 1e-12);
  std::printf("5 cm after calibration: measured %.4f Hz, predicted %.4f Hz (%+.3f %%)\n",
              second.measured_cycle_hz(), second.predicted_cycle_hz(),
              100.0 * (second.measured_cycle_hz() / second.predicted_cycle_hz() - 1.0));
  EXPECT_NEAR(second.measured_cycle_hz() / second.predicted_cycle_hz(), 1.0, 0.002);

  // Settings with another lag keep the model's own overhead for them, plus
  // the correction (not the followed settings' overhead frozen).
  const v1::VendorSettings reference = [] {
    v1::VendorSettings v;
    v.set_distance_counts(51200);
    v.set_vel_limit_rpm(3000);
    v.set_acc_limit_rpm_s(299880);
    v.set_dwell_ms(1);
    return v;
  }();
  v1::PlanResponse modelled;  // the virtual axis runs the default timing
  {
    v1::PlanRequest plan;
    *plan.mutable_predict()->mutable_vendor_settings() = reference;
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->Plan(&ctx, plan, &modelled).ok());
  }
  const v1::ExecuteSummary lagging = RunFiveCycles(*stub, reference);
  EXPECT_NEAR(lagging.per_move_overhead_ms(),
              modelled.per_move_overhead_ms() + fit.overhead_correction_ms(), 1e-9);
  EXPECT_NE(modelled.per_move_overhead_ms(), fit.modelled_overhead_ms());  // another lag indeed

  v1::ListCalibrationsResponse list;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->ListCalibrations(&ctx, v1::ListCalibrationsRequest(), &list).ok());
  }
  ASSERT_EQ(list.calibrations_size(), 1);
  EXPECT_EQ(list.calibrations(0).axis(), "axis0");

  // With an axis, a stage is refused: the axis's own predicts.
  request.mutable_stage()->set_load_kg(10.0);
  v1::CalibrateResponse refused;
  const grpc::Status with_stage = Calibrate(*stub, request, &refused);
  EXPECT_EQ(with_stage.error_code(), grpc::INVALID_ARGUMENT) << with_stage.error_message();
  EXPECT_EQ(BadRequestField(with_stage), "stage") << with_stage.error_message();
}

TEST(Calibrate, ARateAboveTheBoundIsRefusedWithTheBound) {
  ServerProcess server;
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  v1::CalibrateRequest request;
  request.mutable_vendor_settings()->set_distance_counts(51200);
  request.mutable_vendor_settings()->set_vel_limit_rpm(3000);
  request.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
  request.mutable_vendor_settings()->set_dwell_ms(1);
  request.set_axis("axis0");
  request.set_save(true);
  for (const double hz : {3.5, 2.805}) {  // above time-optimal; above the settings' zero-overhead rate
    request.set_measured_cycle_hz(hz);
    v1::CalibrateResponse response;
    const grpc::Status s = Calibrate(*stub, request, &response);
    EXPECT_EQ(s.error_code(), grpc::OUT_OF_RANGE) << hz << ": " << s.error_message();
    EXPECT_EQ(BadRequestField(s), "measured_cycle_hz") << s.error_message();
    EXPECT_NE(s.error_message().find("2.80951"), std::string::npos) << s.error_message();
  }
  for (const double hz : {0.0, -1.0, std::nan("")}) {
    request.set_measured_cycle_hz(hz);
    v1::CalibrateResponse response;
    const grpc::Status s = Calibrate(*stub, request, &response);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << s.error_message();
    EXPECT_EQ(BadRequestField(s), "measured_cycle_hz");
  }
  // Nothing was saved.
  v1::ListCalibrationsResponse list;
  grpc::ClientContext ctx;
  ASSERT_TRUE(stub->ListCalibrations(&ctx, v1::ListCalibrationsRequest(), &list).ok());
  EXPECT_EQ(list.calibrations_size(), 0);
}

// As a user does it: shuttlectl calibrate --axis axis0 --save, then
// shuttlectl calibrations lists the saved calibration.
TEST(CalibrateCli, SavesForAnAxisAndListsIt) {
  ServerProcess server({"--config", Config()});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  int code = -1;
  const std::string saved = RunCommand(
      cli + " calibrate --counts 38400 --vel-limit 3000rpm --acc-limit 299880rpm/s --dwell 1ms "
            "--measured-rate 3.05hz --axis axis0 --save --json 2>&1",
      &code);
  EXPECT_EQ(code, 0) << saved;
  EXPECT_NE(saved.find("saved"), std::string::npos) << saved;
  const std::string listed = RunCommand(cli + " calibrations --json 2>&1", &code);
  EXPECT_EQ(code, 0) << listed;
  EXPECT_NE(listed.find("measured rate 3.05 Hz"), std::string::npos) << listed;
  // A rate no drive can explain is refused, with the range, from the CLI too.
  const std::string refused = RunCommand(
      cli + " calibrate --counts 38400 --vel-limit 3000rpm --acc-limit 299880rpm/s --dwell 1ms "
            "--measured-rate 0.0083hz --axis axis0 --save 2>&1",
      &code);
  EXPECT_EQ(code, 31) << refused;  // 20 + OUT_OF_RANGE
  EXPECT_NE(refused.find("a drive adds [0, 1100] ms"), std::string::npos) << refused;
}

// Issue 25, item 5, through the CLI: a Plan that names an axis plans with
// its latest saved calibration, and says what it took; the next save moves
// it; a stage given with the axis and an unknown axis are refused.
TEST(CalibrateCli, APlanForTheAxisUsesItsSavedCalibration) {
  ServerProcess server({"--config", Config()});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  int code = -1;
  const std::string before =
      RunCommand(cli + " plan --axis axis0 --stroke 4cm --omit-trajectory --json 2>&1", &code);
  ASSERT_EQ(code, 0) << before;
  const std::string saved = RunCommand(
      cli + " calibrate --counts 38400 --vel-limit 3000rpm --acc-limit 299880rpm/s --dwell 1ms "
            "--measured-rate 3.05hz --axis axis0 --save --json 2>&1",
      &code);
  ASSERT_EQ(code, 0) << saved;
  const std::string after =
      RunCommand(cli + " plan --axis axis0 --stroke 4cm --omit-trajectory --json 2>&1", &code);
  ASSERT_EQ(code, 0) << after;
  // The fit's per-move overhead at its own stroke, and the plan's at 4 cm:
  // the same settings' lag, so the same overhead.
  const double fitted = std::stod(JsonValue(saved, "per_move_overhead_ms", "saved"));
  const double planned = std::stod(JsonValue(after, "per_move_overhead_ms", "recommendation"));
  const double uncalibrated =
      std::stod(JsonValue(before, "per_move_overhead_ms", "recommendation"));
  std::printf("plan --axis axis0 --stroke 4cm: per_move_overhead_ms %.4f before the calibration, "
              "%.4f after (fitted %.4f)\n",
              uncalibrated, planned, fitted);
  EXPECT_NEAR(planned, fitted, 0.05);
  EXPECT_GT(planned - uncalibrated, 1.0);
  EXPECT_EQ(JsonValue(after, "calibrated", "axis"), "true") << after;
  EXPECT_EQ(JsonValue(after, "calibration_source", "axis"), "measured rate 3.05 Hz") << after;
  EXPECT_EQ(JsonValue(before, "calibrated", "axis"), "false") << before;

  // An Execute of a rate on the calibrated axis plans with the calibration
  // it is predicted with: settings that keep 2 Hz are predicted at 2 Hz.
  const std::string executed = RunCommand(
      cli + " --json execute --stroke 4cm --rate 2hz --cycles 3 --telemetry-rate 10hz 2>/dev/null",
      &code);
  ASSERT_EQ(code, 0) << executed;
  const double executed_hz = std::stod(JsonValue(executed, "predicted_cycle_hz"));
  std::printf("execute --stroke 4cm --rate 2hz on the calibrated axis: predicted %.4f Hz\n",
              executed_hz);
  EXPECT_NEAR(executed_hz, 2.0, 0.01);

  const std::string staged =
      RunCommand(cli + " plan --axis axis0 --stroke 4cm --load 10kg 2>&1", &code);
  EXPECT_NE(code, 0) << staged;
  EXPECT_NE(staged.find("give no stage with an axis"), std::string::npos) << staged;
  const std::string unknown = RunCommand(cli + " plan --axis nope --stroke 4cm 2>&1", &code);
  EXPECT_NE(code, 0) << unknown;
  EXPECT_NE(unknown.find("no such axis (known: axis0"), std::string::npos) << unknown;
}

}  // namespace
}  // namespace shuttle::testing
