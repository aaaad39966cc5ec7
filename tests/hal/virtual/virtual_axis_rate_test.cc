// The measured cycle rate of the virtual stage (cycle meter on its
// telemetry) against the commanded kinematics where the envelope follows
// easily, and against the planner's prediction of the real rate where it
// does not (METHOD.md §4, "Predicting what the motor really does").
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/testing/readme_figures.h"
#include "shuttle/hal/cycle_meter.h"
#include "shuttle/hal/virtual/virtual_axis.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/units.h"
#include "shuttle/planner/vendor.h"
#include "virtual_test_support.h"

namespace shuttle::hal::virtual_stage {
namespace {

using testing::AcceleratedConfig;
using testing::MakeEnabledAxis;
using testing::MoveOf;
using testing::RunMotion;
using testing::RunRecord;

// Returns the commanded cycle period [s] of a trapezoid (or triangle) move
// of `stroke_m` at the limits, with dwell and the drive's per-move time: the
// RAS delay, the verify time and the extra delay `delay_ms`.
double CommandedPeriod(const planner::StageModel& stage, const VendorMove& move, double delay_ms) {
  const double angle =
      planner::CountsToStroke(stage, move.distance_counts) / stage.MetresPerRadian();
  const double v = planner::RpmToRadPerS(move.vel_limit_rpm);
  const double a = planner::RpmPerSToRadPerS2(move.acc_limit_rpm_s);
  const double t = angle * a >= v * v ? angle / v + v / a : 2.0 * std::sqrt(angle / a);
  return 2.0 * (t + 1e-3 * (move.dwell_ms + delay_ms));
}

TEST(VirtualAxisRate, FollowsTheCommandWhereTheEnvelopeEasilyCan) {
  for (const double delay_ms : {0.0, 5.0}) {
    VirtualAxisConfig config = AcceleratedConfig();
    config.move_done_delay_ms = delay_ms;
    const double drive_ms = config.ras_delay_ms + config.move_done_verify_ms;
    auto axis = MakeEnabledAxis(config);
    ASSERT_NE(axis, nullptr);
    const VendorMove move = MoveOf(config, 0.04, 1000.0, 20000.0, 1.0, 6);
    const RunRecord run = RunMotion(*axis, move);
    ASSERT_TRUE(run.ended);
    EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
    EXPECT_EQ(run.status.completed_cycles, 6);
    const CycleMeasurement m = MeasureCycles(run.samples);
    ASSERT_EQ(m.periods_s.size(), 5u);
    const double commanded_hz = 1.0 / CommandedPeriod(config.stage, move, delay_ms + drive_ms);
    const double error = m.mean_rate_hz / commanded_hz - 1.0;
    std::printf(
        "easy settings, delay %.0f ms: measured %.5f Hz, commanded %.5f Hz, error %+.3f %%\n",
        delay_ms, m.mean_rate_hz, commanded_hz, 100.0 * error);
    EXPECT_NEAR(error, 0.0, 0.01);
  }
}

TEST(VirtualAxisRate, ReferenceSettingsAgreeWithThePrediction) {
  const planner::StageModel stage = planner::ReferenceStage();
  std::vector<double> measured_hz, predicted_hz, error_percent;
  for (const double stroke_cm : {1.5, 2.0, 3.0, 4.0, 5.0, 7.5, 10.0}) {
    VirtualAxisConfig config = AcceleratedConfig();
    auto axis = MakeEnabledAxis(config);
    ASSERT_NE(axis, nullptr);
    const VendorMove move = MoveOf(config, 0.01 * stroke_cm, 3000.0, 299880.0, 1.0, 5);
    const RunRecord run = RunMotion(*axis, move);
    ASSERT_TRUE(run.ended);
    EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
    const CycleMeasurement m = MeasureCycles(run.samples);
    ASSERT_EQ(m.periods_s.size(), 4u);

    planner::VendorSettings settings;
    settings.distance_counts = move.distance_counts;
    settings.vel_limit_rpm = move.vel_limit_rpm;
    settings.acc_limit_rpm_s = move.acc_limit_rpm_s;
    settings.dwell_ms = move.dwell_ms;
    settings.move_done_delay_ms = config.move_done_delay_ms;
    settings.timing.ras_delay_ms = config.ras_delay_ms;
    settings.timing.move_done_verify_ms = config.move_done_verify_ms;
    settings.timing.in_range_window_counts = config.in_range_window_counts;
    const absl::StatusOr<planner::VendorPrediction> predicted =
        planner::PredictVendorCycle(stage, planner::EnvelopeOptions{}, settings);
    ASSERT_TRUE(predicted.ok()) << predicted.status();
    double peak_lag = 0.0;
    for (const AxisSample& s : run.samples) {
      peak_lag = std::max(peak_lag, std::fabs(s.commanded_position_m - s.position_m));
    }
    const double error = m.mean_rate_hz / predicted->predicted_cycle_hz - 1.0;
    std::printf(
        "stroke %5.1f cm: measured %.4f Hz, predicted %.4f Hz, error %+.2f %% "
        "(peak lag %.0f counts)\n",
        stroke_cm, m.mean_rate_hz, predicted->predicted_cycle_hz, 100.0 * error,
        peak_lag / stage.screw.lead_m * stage.motor.encoder_counts_per_rev);
    // Reached: -0.77 % to -0.06 %; the drive's own timing is 3 to 12 % of
    // the period over these strokes, so a prediction without it fails here.
    EXPECT_NEAR(error, 0.0, 0.01);
    measured_hz.push_back(m.mean_rate_hz);
    predicted_hz.push_back(predicted->predicted_cycle_hz);
    error_percent.push_back(100.0 * error);
  }
  // The README's table ("Virtual stage against the prediction") is these
  // figures, as printed (3 decimals, the error 2): a figure that drifts fails.
  const std::string readme = std::string(SHUTTLE_SOURCE_DIR) + "/README.md";
  const std::string marker = "**Virtual stage against the prediction.**";
  for (const auto& [label, figures, rounding] :
       {std::tuple{"measured", &measured_hz, 0.0005}, std::tuple{"predicted", &predicted_hz, 0.0005},
        std::tuple{"error", &error_percent, 0.005}}) {
    const std::vector<double> printed = shuttle::testing::ReadmeTableRow(readme, marker, label);
    ASSERT_EQ(printed.size(), figures->size()) << "README row '" << label << "' after " << marker;
    for (size_t i = 0; i < printed.size(); ++i) {
      EXPECT_NEAR(printed[i], (*figures)[i], rounding + 1e-9)
          << "README.md's " << label << " figure " << i << " has drifted from the code";
    }
  }
}

TEST(VirtualAxisRate, ExtraFrictionInThePlantLowersTheMeasuredRate) {
  double rate_hz[2] = {0.0, 0.0};
  for (int with_extra = 0; with_extra < 2; ++with_extra) {
    VirtualAxisConfig config = AcceleratedConfig();
    // The extra viscous term keeps the axis below 3000 rpm, so it falls ever
    // further behind the command: allow it a longer lag than by default.
    config.tracking_limit_counts = 20000.0;
    if (with_extra == 1) {
      config.faults.extra_coulomb_n_m = 0.05;
      config.faults.extra_viscous_n_m_s_per_rad = 0.002;
    }
    auto axis = MakeEnabledAxis(config);
    ASSERT_NE(axis, nullptr);
    const RunRecord run = RunMotion(*axis, MoveOf(config, 0.04, 3000.0, 299880.0, 1.0, 4));
    ASSERT_TRUE(run.ended);
    EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
    rate_hz[with_extra] = MeasureCycles(run.samples).mean_rate_hz;
  }
  std::printf("4 cm, reference settings: %.4f Hz as modelled, %.4f Hz with extra friction\n",
              rate_hz[0], rate_hz[1]);
  EXPECT_GT(rate_hz[1], 0.0);
  EXPECT_LT(rate_hz[1], rate_hz[0] * 0.99);
}

TEST(VirtualAxisRate, AcceleratedClockRunsFarFasterThanRealTime) {
  const VirtualAxisConfig config = AcceleratedConfig();
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, MoveOf(config, 0.10, 3000.0, 299880.0, 1.0, 20));
  ASSERT_TRUE(run.ended);
  ASSERT_FALSE(run.samples.empty());
  const double simulated_s = run.samples.back().time_s;
  // Reported, not asserted: wall time depends on the machine and its load.
  std::printf(
      "accelerated clock: %.2f s simulated in %.4f s wall, %.0fx real time "
      "(%.0f servo ticks/s, telemetry drained by the test)\n",
      simulated_s, run.wall_s, simulated_s / run.wall_s,
      simulated_s * config.servo_rate_hz / run.wall_s);
  EXPECT_EQ(run.status.completed_cycles, 20);
}

TEST(VirtualAxisRate, RealTimeClockFollowsTheWallClock) {
  VirtualAxisConfig config;  // kRealTime
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, MoveOf(config, 0.01, 3000.0, 299880.0, 1.0, 2));
  ASSERT_TRUE(run.ended);
  ASSERT_FALSE(run.samples.empty());
  std::printf("real-time clock: %.3f s simulated in %.3f s wall\n", run.samples.back().time_s,
              run.wall_s);
  EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
  EXPECT_EQ(run.status.telemetry_dropped, 0);
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage
