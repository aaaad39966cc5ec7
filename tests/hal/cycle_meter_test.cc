// The cycle meter of the HAL core on synthetic telemetry: clean and noisy
// reciprocation, dwell, position-only records, short records.
#include "shuttle/hal/cycle_meter.h"

#include <cmath>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/planner/units.h"

namespace shuttle::hal {
namespace {

using planner::kTwoPi;

// Returns samples of x = D (1 - cos(2 pi f t)) / 2 at `rate_hz` for `cycles`.
std::vector<AxisSample> Sinusoid(double stroke_m, double f_hz, int cycles, double rate_hz) {
  std::vector<AxisSample> out;
  const int n = static_cast<int>(std::lround(cycles / f_hz * rate_hz));
  for (int i = 0; i <= n; ++i) {
    AxisSample s;
    s.time_s = i / rate_hz;
    s.position_m = 0.5 * stroke_m * (1.0 - std::cos(kTwoPi * f_hz * s.time_s));
    s.velocity_m_s = 0.5 * stroke_m * kTwoPi * f_hz * std::sin(kTwoPi * f_hz * s.time_s);
    out.push_back(s);
  }
  return out;
}

// Returns samples of back-and-forth triangle-velocity moves (each `move_s`
// long, peak speed `v`), with `dwell_s` at rest after each, `cycles` times;
// `jitter_s` varies each dwell by +/- that much (seeded).
std::vector<AxisSample> Shuttle(double move_s, double v, double dwell_s, int cycles, double rate_hz,
                                double jitter_s = 0.0) {
  std::vector<AxisSample> out;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-jitter_s, jitter_s);
  double t0 = 0.0;
  double x0 = 0.0;
  for (int m = 0; m < 2 * cycles; ++m) {
    const double dir = m % 2 == 0 ? 1.0 : -1.0;
    const double dwell = dwell_s + jitter(rng);
    const double end = t0 + move_s + dwell;
    for (double t = std::ceil(t0 * rate_hz) / rate_hz; t < end; t += 1.0 / rate_hz) {
      const double u = std::min((t - t0) / move_s, 1.0);
      AxisSample s;
      s.time_s = t;
      const double half = 0.5;
      const double speed = u < half ? 2.0 * v * u : 2.0 * v * (1.0 - u);
      const double dist =
          u < half ? v * u * u * move_s : v * move_s * (0.5 - (1.0 - u) * (1.0 - u));
      s.velocity_m_s = dir * speed;
      s.position_m = x0 + dir * dist;
      out.push_back(s);
    }
    x0 += dir * v * move_s * 0.5;
    t0 = end;
  }
  return out;
}

TEST(CycleMeter, SinusoidGivesItsFrequency) {
  const CycleMeasurement m = MeasureCycles(Sinusoid(0.04, 2.0, 5, 1000.0));
  ASSERT_EQ(m.crossing_times_s.size(), 5u);
  ASSERT_EQ(m.periods_s.size(), 4u);  // the first partial cycle and the last return are skipped
  for (double p : m.periods_s) EXPECT_NEAR(p, 0.5, 1e-9);
  EXPECT_NEAR(m.mean_rate_hz, 2.0, 1e-9);
  EXPECT_NEAR(m.peak_speed_m_s, 0.02 * kTwoPi * 2.0, 1e-3);
}

TEST(CycleMeter, DwellIsPartOfThePeriod) {
  const double move_s = 0.1;
  const double dwell_s = 0.02;
  const CycleMeasurement m = MeasureCycles(Shuttle(move_s, 0.5, dwell_s, 6, 10000.0));
  ASSERT_EQ(m.periods_s.size(), 5u);
  for (double p : m.periods_s) EXPECT_NEAR(p, 2.0 * (move_s + dwell_s), 1e-6);
  EXPECT_NEAR(m.mean_rate_hz, 1.0 / (2.0 * (move_s + dwell_s)), 1e-5);
}

TEST(CycleMeter, PerCyclePeriodsFollowTheRecord) {
  const CycleMeasurement m = MeasureCycles(Shuttle(0.1, 0.5, 0.02, 8, 10000.0, 0.005));
  ASSERT_EQ(m.periods_s.size(), 7u);
  double sum = 0.0;
  for (double p : m.periods_s) {
    EXPECT_GT(p, 2.0 * (0.1 + 0.015) - 1e-6);
    EXPECT_LT(p, 2.0 * (0.1 + 0.025) + 1e-6);
    sum += p;
  }
  EXPECT_NEAR(m.mean_period_s, sum / 7.0, 1e-12);
}

TEST(CycleMeter, NoiseBelowTheHysteresisMakesNoReversal) {
  std::vector<AxisSample> samples = Shuttle(0.1, 0.5, 0.05, 4, 10000.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);  // 2 % of the peak speed
  for (AxisSample& s : samples) s.velocity_m_s += noise(rng);
  const CycleMeasurement m = MeasureCycles(samples);
  ASSERT_EQ(m.periods_s.size(), 3u);
  for (double p : m.periods_s) EXPECT_NEAR(p, 0.3, 5e-3);
}

TEST(CycleMeter, PositionOnlyRecordsUseFiniteDifferences) {
  std::vector<AxisSample> samples = Sinusoid(0.02, 3.0, 4, 2000.0);
  for (AxisSample& s : samples) s.velocity_m_s = 0.0;
  const CycleMeasurement m = MeasureCycles(samples);
  ASSERT_EQ(m.periods_s.size(), 3u);
  EXPECT_NEAR(m.mean_rate_hz, 3.0, 1e-3);
}

TEST(CycleMeter, ShortRecordsGiveNoRate) {
  EXPECT_EQ(MeasureCycles({}).mean_rate_hz, 0.0);
  EXPECT_TRUE(MeasureCycles(Sinusoid(0.02, 1.0, 1, 1000.0)).periods_s.empty());
  std::vector<AxisSample> at_rest(100);
  for (size_t i = 0; i < at_rest.size(); ++i) at_rest[i].time_s = 1e-3 * i;
  const CycleMeasurement m = MeasureCycles(at_rest);
  EXPECT_TRUE(m.crossing_times_s.empty());
  EXPECT_EQ(m.mean_rate_hz, 0.0);
}

}  // namespace
}  // namespace shuttle::hal
