// The per-cycle rows against the meter and against a synthetic motion whose
// every figure is known in closed form.
#include "shuttle/server/motion/cycle_reducer.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/hal/cycle_meter.h"

namespace shuttle::server {
namespace {

constexpr double kPi = 3.14159265358979323846;

// x(t) = A (1 - cos(2 pi f t)) / 2 from rest at 0, `cycles` cycles at
// `rate_hz`, sampled at `sample_hz`; torque = T sin(2 pi f t) and a
// commanded position 0.1 mm ahead, so every row's figure is known.
std::vector<hal::AxisSample> Cosine(double stroke_m, double rate_hz, int cycles, double sample_hz) {
  std::vector<hal::AxisSample> samples;
  const int n = static_cast<int>(cycles * sample_hz / rate_hz);
  for (int i = 0; i <= n; ++i) {
    const double t = i / sample_hz;
    const double w = 2 * kPi * rate_hz;
    hal::AxisSample s;
    s.time_s = t;
    s.position_m = stroke_m * (1 - std::cos(w * t)) / 2;
    s.velocity_m_s = stroke_m * w * std::sin(w * t) / 2;
    s.torque_n_m = 1.5 * std::sin(w * t);
    s.commanded_position_m = s.position_m + 1e-4;
    s.alerts = (i == n / 2) ? hal::kAlertTorqueSaturated : 0u;
    samples.push_back(s);
  }
  return samples;
}

TEST(CycleReducer, GivesOneRowACycleWithTheMetersPeriodsAndKnownFigures) {
  const double stroke_m = 0.04, rate_hz = 2.0;
  const int cycles = 10;
  const std::vector<hal::AxisSample> samples = Cosine(stroke_m, rate_hz, cycles, 1000.0);
  CycleReducer reducer(0.0, stroke_m);
  std::vector<CycleCompleted> rows;
  for (const hal::AxisSample& s : samples) {
    if (auto row = reducer.Add(s)) rows.push_back(*row);
  }
  if (auto last = reducer.Finish(cycles)) rows.push_back(*last);
  EXPECT_FALSE(reducer.Finish(cycles).has_value());  // once

  const hal::CycleMeasurement measured = hal::MeasureCycles(samples);
  ASSERT_EQ(rows.size(), static_cast<size_t>(cycles));
  ASSERT_EQ(measured.periods_s.size(), static_cast<size_t>(cycles - 1));
  for (int k = 0; k < cycles; ++k) {
    const CycleCompleted& r = rows[k];
    SCOPED_TRACE(k);
    EXPECT_EQ(r.cycle, k + 1);
    EXPECT_NEAR(r.start_time_s, measured.crossing_times_s[k], 1e-12);
    EXPECT_DOUBLE_EQ(r.period_s, k + 1 < cycles ? measured.periods_s[k] : 0.0);
    EXPECT_NEAR(r.max_position_m, stroke_m, 1e-6);
    // The return's end: 0 in every closed cycle; the last ends at rest at 0 too.
    EXPECT_NEAR(r.min_position_m, 0.0, 1e-6);
    EXPECT_NEAR(r.peak_speed_m_s, stroke_m * kPi * rate_hz, 1e-4);
    EXPECT_NEAR(r.peak_torque_n_m, 1.5, 1e-4);
    EXPECT_NEAR(r.rms_torque_n_m, 1.5 / std::sqrt(2.0), 2e-3);
    EXPECT_NEAR(r.max_following_error_m, 1e-4, 1e-12);
  }
  // The one alert lands in the cycle it was seen in, and only there.
  int with_alert = 0;
  for (const CycleCompleted& r : rows) with_alert += r.alerts != 0 ? 1 : 0;
  EXPECT_EQ(with_alert, 1);
  EXPECT_NEAR(reducer.mean_rate_hz(), measured.mean_rate_hz, 1e-12);
}

TEST(CycleReducer, WritesNoRowForACycleTheAxisDidNotComplete) {
  const std::vector<hal::AxisSample> samples = Cosine(0.04, 2.0, 3, 1000.0);
  CycleReducer reducer(0.0, 0.04);
  int rows = 0;
  for (const hal::AxisSample& s : samples) rows += reducer.Add(s).has_value() ? 1 : 0;
  EXPECT_EQ(rows, 2);
  // Stopped in the third cycle: the axis counts 2, so the open one is no row.
  EXPECT_FALSE(reducer.Finish(2).has_value());
  EXPECT_EQ(reducer.rows(), 2);
}

TEST(CycleMeter, KeepsNoHistoryWhenAskedAndMeasuresTheSame) {
  const std::vector<hal::AxisSample> samples = Cosine(0.04, 2.0, 50, 1000.0);
  hal::CycleMeterOptions lean;
  lean.keep_history = false;
  hal::CycleMeter kept(0.0, 0.04), constant(0.0, 0.04, lean);
  for (const hal::AxisSample& s : samples) {
    EXPECT_EQ(kept.Add(s), constant.Add(s));
  }
  EXPECT_TRUE(constant.measurement().periods_s.empty());
  EXPECT_EQ(constant.cycles(), kept.cycles());
  EXPECT_EQ(constant.cycles(), 49);
  EXPECT_DOUBLE_EQ(constant.mean_rate_hz(), kept.mean_rate_hz());
}

}  // namespace
}  // namespace shuttle::server
