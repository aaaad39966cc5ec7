// Stop conditions (issue 24, item 4): the refusals, and each limit on rows
// made to cross it at a known cycle.
#include "shuttle/server/motion/stop_conditions.h"

#include <cmath>

#include "gtest/gtest.h"

namespace shuttle::server {
namespace {

CycleCompleted Row(int cycle, double period_s) {
  CycleCompleted row;
  row.cycle = cycle;
  row.period_s = period_s;
  row.max_following_error_m = 1e-5;
  row.peak_torque_n_m = 2.0;
  return row;
}

std::string Refusal(const StopConditions& c) {
  const absl::Status s = ValidateStopConditions(c, 1000.0, 2.0);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  return std::string(s.message());
}

TEST(StopConditions, BadLimitsAreRefusedNamingTheField) {
  EXPECT_TRUE(ValidateStopConditions(StopConditions{}, 1000.0, 2.0).ok());
  StopConditions c;
  c.rate_drift_fraction = -0.05;
  EXPECT_EQ(Refusal(c).rfind("stop_if.rate_drift_fraction = -0.05", 0), 0u) << Refusal(c);
  c.rate_drift_fraction = NAN;
  EXPECT_EQ(Refusal(c).rfind("stop_if.rate_drift_fraction = nan", 0), 0u) << Refusal(c);
  // Finer than one 1 ms sample of a 500 ms cycle (0.002).
  c.rate_drift_fraction = 0.001;
  EXPECT_NE(Refusal(c).find("resolution, 0.002"), std::string::npos) << Refusal(c);
  c = {};
  c.max_duration_s = 400.0 * 24 * 3600;
  EXPECT_NE(Refusal(c).find("stop_if.max_duration_s"), std::string::npos);
  c = {};
  c.max_following_error_m = -1e-3;
  EXPECT_NE(Refusal(c).find("stop_if.max_following_error_m = -0.001"), std::string::npos);
  c = {};
  c.max_peak_torque_n_m = INFINITY;
  EXPECT_NE(Refusal(c).find("stop_if.max_peak_torque_n_m = inf"), std::string::npos);
  c = {};
  c.drift_baseline_cycles = 0;
  EXPECT_NE(Refusal(c).find("stop_if.drift_baseline_cycles = 0"), std::string::npos);
}

// The period grows by 0.01 % a cycle from cycle 101: the watch stops at the
// first cycle whose last-100 mean rate is more than 1 % from the first
// 100's, found here by summing the periods afresh at every cycle.
TEST(StopConditions, ARateDriftStopsAtTheCycleItCrosses) {
  StopConditions c;
  c.rate_drift_fraction = 0.01;
  c.drift_baseline_cycles = 100;
  StopConditionWatch watch(c);
  const auto period = [](int k) { return 0.5 * (k <= 100 ? 1.0 : 1.0 + 1e-4 * (k - 100)); };
  int crossed_at = 0;
  double drift = 0.0;
  for (int k = 1; k <= 2000 && crossed_at == 0; ++k) {
    if (std::optional<LimitCrossed> crossed = watch.Check(Row(k, period(k)))) {
      EXPECT_EQ(crossed->limit, "rate_drift_fraction");
      EXPECT_EQ(crossed->cycle, k);
      crossed_at = k;
      drift = crossed->value;
    }
  }
  // The reference: the first k whose last-100 mean rate is 1 % below.
  int expected = 0;
  for (int k = 100; k <= 2000 && expected == 0; ++k) {
    double sum = 0.0;
    for (int j = k - 99; j <= k; ++j) sum += period(j);
    if (std::fabs(100.0 / sum - 2.0) / 2.0 > 0.01) expected = k;
  }
  EXPECT_EQ(crossed_at, expected);
  EXPECT_LT(drift, -0.01);
  EXPECT_GT(drift, -0.0102);
}

TEST(StopConditions, FollowingErrorPeakTorqueAndDuration) {
  StopConditions c;
  c.max_following_error_m = 1e-3;
  c.max_peak_torque_n_m = 3.0;
  c.max_duration_s = 60.0;
  StopConditionWatch watch(c);
  CycleCompleted row = Row(7, 0.5);
  EXPECT_FALSE(watch.Check(row).has_value());
  row.max_following_error_m = 1.5e-3;
  std::optional<LimitCrossed> crossed = watch.Check(row);
  ASSERT_TRUE(crossed.has_value());
  EXPECT_EQ(crossed->limit, "max_following_error_m");
  EXPECT_EQ(crossed->cycle, 7);
  EXPECT_NE(DescribeLimit(*crossed).find("cycle 7's following error of 1.5 mm"),
            std::string::npos)
      << DescribeLimit(*crossed);
  row = Row(8, 0.5);
  row.peak_torque_n_m = 3.2;
  crossed = watch.Check(row);
  ASSERT_TRUE(crossed.has_value());
  EXPECT_EQ(crossed->limit, "max_peak_torque_n_m");
  EXPECT_FALSE(watch.CheckDuration(59.9, 120).has_value());
  crossed = watch.CheckDuration(60.0, 121);
  ASSERT_TRUE(crossed.has_value());
  EXPECT_EQ(crossed->limit, "max_duration_s");
  EXPECT_EQ(crossed->cycle, 121);
  // Unset, nothing is checked.
  StopConditionWatch none(StopConditions{});
  row.max_following_error_m = 1.0;
  EXPECT_FALSE(none.Check(row).has_value());
  EXPECT_FALSE(none.CheckDuration(1e9, 1).has_value());
}

}  // namespace
}  // namespace shuttle::server

namespace shuttle::server {
namespace {

// Cycles over a rated torque of 2 N m (at any speed) for 3 s in a row stop
// the run; one cycle within it starts the count again.
TEST(StopConditions, AnRmsTorqueOverTheRatedCurveForTheSetTimeStops) {
  StopConditions c;
  c.rms_over_rated_s = 3.0;
  StopConditionWatch watch(c, [](double) { return 2.0; });
  int crossed_at = 0;
  for (int k = 1; k <= 40 && crossed_at == 0; ++k) {
    CycleCompleted row;
    row.cycle = k;
    row.period_s = 0.5;
    row.rms_speed_m_s = 0.1;
    row.rms_torque_n_m = k == 5 ? 1.9 : 2.2;  // cycle 5 is within the rating
    if (std::optional<LimitCrossed> crossed = watch.Check(row)) {
      EXPECT_EQ(crossed->limit, "rms_over_rated_s");
      EXPECT_DOUBLE_EQ(crossed->rated_torque_n_m, 2.0);
      EXPECT_NE(DescribeLimit(*crossed).find("RMS torque 2.2 N m, rated 2 N m"), std::string::npos)
          << DescribeLimit(*crossed);
      crossed_at = k;
    }
  }
  EXPECT_EQ(crossed_at, 11);  // cycles 1-4 are 2 s; after cycle 5, 6-11 are 3 s
  StopConditions bad;
  bad.rms_over_rated_s = 10.0;
  EXPECT_NE(ValidateStopConditions(bad, 1000.0, 2.0, false).message().find("rated curve"),
            std::string::npos);
  bad.rms_over_rated_s = -1.0;
  EXPECT_NE(ValidateStopConditions(bad, 1000.0, 2.0).message().find("stop_if.rms_over_rated_s = -1"),
            std::string::npos);
}

}  // namespace
}  // namespace shuttle::server
