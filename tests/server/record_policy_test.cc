// The record policy (issue 24, item 5): its schedule against a brute-force
// count, its size estimate, its hours, and the ring's windows around events.
#include "shuttle/server/motion/record_policy.h"

#include <cmath>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace shuttle::server {
namespace {

TEST(RecordPolicy, TheScheduleKeepsTheFirstCyclesThenAboutNinetyADecade) {
  const RecordPolicy policy;
  for (int64_t c = 1; c <= 100; ++c) EXPECT_TRUE(KeepsCycle(policy, c)) << c;
  EXPECT_FALSE(KeepsCycle(policy, 101));
  EXPECT_TRUE(KeepsCycle(policy, 110));
  EXPECT_TRUE(KeepsCycle(policy, 1000));
  EXPECT_FALSE(KeepsCycle(policy, 1010));
  EXPECT_TRUE(KeepsCycle(policy, 1100));
  EXPECT_TRUE(KeepsCycle(policy, 10000));
  EXPECT_FALSE(KeepsCycle(policy, 10100));
  EXPECT_TRUE(KeepsCycle(policy, 11000));
  EXPECT_EQ(KeptCycles(policy, 100), 100);
  EXPECT_EQ(KeptCycles(policy, 1000), 190);
  EXPECT_EQ(KeptCycles(policy, 1000000), 100 + 4 * 90);
  RecordPolicy all;
  all.keep_all_telemetry = true;
  EXPECT_TRUE(KeepsCycle(all, 123457));
  EXPECT_EQ(KeptCycles(all, 123457), 123457);
}

// KeptCycles is the count KeepsCycle gives, for random policies and lengths
// (fixed seed; a failure prints the policy and the length).
TEST(RecordPolicy, KeptCyclesCountsWhatKeepsCycleKeeps) {
  std::mt19937_64 random(24);
  for (int trial = 0; trial < 40; ++trial) {
    RecordPolicy policy;
    policy.full_rate_cycles = std::uniform_int_distribution<int64_t>(1, 3000)(random);
    const int64_t cycles = std::uniform_int_distribution<int64_t>(1, 200000)(random);
    int64_t counted = 0;
    for (int64_t c = 1; c <= cycles; ++c) counted += KeepsCycle(policy, c) ? 1 : 0;
    EXPECT_EQ(KeptCycles(policy, cycles), counted)
        << "full_rate_cycles " << policy.full_rate_cycles << ", cycles " << cycles;
  }
}

TEST(RecordPolicy, TheEstimateGrowsWithTheCyclesAndTheHoursInvertIt) {
  const RecordPolicy policy;
  const double samples_per_cycle = 500;  // 1 kHz at 2 Hz
  double before = 0.0;
  for (int64_t cycles : {1, 10, 100, 1000, 100000, 1000000}) {
    const double bytes = EstimateRecordBytes(policy, cycles, samples_per_cycle, 1000.0);
    EXPECT_GT(bytes, before) << cycles;
    before = bytes;
  }
  // The bound: a 10^6-cycle run at 4 cm and 2 Hz under 256 MB.
  EXPECT_LT(EstimateRecordBytes(policy, 1000000, samples_per_cycle, 1000.0), 256e6);
  // Short runs keep everything: no more than all their samples.
  EXPECT_DOUBLE_EQ(EstimateRecordBytes(policy, 10, samples_per_cycle, 1000.0),
                   10 * kCycleRowBytes + 10 * samples_per_cycle * kSampleBytes);
  const double free_bytes = 1e9;
  const double hours = HoursOfRecording(policy, free_bytes, 2.0, 1000.0);
  const int64_t cycles = static_cast<int64_t>(hours * 3600.0 * 2.0);
  EXPECT_LE(EstimateRecordBytes(policy, cycles, samples_per_cycle, 1000.0), free_bytes);
  EXPECT_GT(EstimateRecordBytes(policy, cycles + 2, samples_per_cycle, 1000.0), free_bytes);
  EXPECT_EQ(HoursOfRecording(policy, 0.0, 2.0, 1000.0), 0.0);
}

TEST(RecordPolicy, AnInvalidPolicyNamesItsField) {
  RecordPolicy policy;
  policy.event_window_s = -1.0;
  EXPECT_NE(ValidateRecordPolicy(policy).message().find("record.event_window_s = -1"),
            std::string::npos)
      << ValidateRecordPolicy(policy);
  policy.event_window_s = NAN;
  EXPECT_FALSE(ValidateRecordPolicy(policy).ok());
  policy = {};
  policy.full_rate_cycles = 2000000;
  EXPECT_NE(ValidateRecordPolicy(policy).message().find("record.full_rate_cycles"),
            std::string::npos);
  EXPECT_TRUE(ValidateRecordPolicy(RecordPolicy{}).ok());
}

hal::AxisSample SampleAt(int64_t i, uint32_t alerts = 0) {
  hal::AxisSample s;
  s.time_s = 1e-3 * static_cast<double>(i);
  s.alerts = alerts;
  return s;
}

// 10 samples a cycle at 1 kHz (0.01 s a cycle), the first 2 cycles kept
// whole, a 0.05 s window, 200 cycles: samples come out in time order; the
// schedule keeps cycles 1-100 (its first 100 are whole) and then 110, 120,
// ...; an event keeps the 50 samples before and after it, the end the 50
// before it; what is decided moves with the ring.
TEST(TelemetryKeeper, KeepsTheScheduleAndTheWindowsAroundEventsInTimeOrder) {
  RecordPolicy policy;
  policy.full_rate_cycles = 2;
  policy.event_window_s = 0.05;
  TelemetryKeeper keeper(policy, 1000.0);
  std::vector<hal::AxisSample> kept;
  constexpr int64_t kSamples = 2000;
  for (int64_t i = 0; i < kSamples; ++i) {
    // A fault's alert rises at 1535 (cycle 154) and at 1775 (cycle 178).
    const uint32_t alerts = i == 1535 || i == 1775 ? hal::kAlertTrackingError : 0u;
    keeper.Add(SampleAt(i, alerts), i, i / 10 + 1, kept);
    if (i == 999) {
      EXPECT_EQ(keeper.decided_through(), 1000);  // cycles kept whole: no wait
    }
    if (i == 1200) {
      EXPECT_EQ(keeper.decided_through(), 1201 - 50);  // the ring's 50 wait
    }
  }
  keeper.MarkEvent(kept);  // the end, at the end of cycle 200 (kept by the schedule)
  EXPECT_EQ(keeper.decided_through(), kSamples);
  for (size_t k = 1; k < kept.size(); ++k) {
    ASSERT_LT(kept[k - 1].time_s, kept[k].time_s) << "sample " << k << " out of order";
  }
  std::vector<bool> is_kept(kSamples, false);
  for (const hal::AxisSample& s : kept) is_kept[std::lround(s.time_s * 1e3)] = true;
  for (int64_t i = 0; i < 1000; ++i) ASSERT_TRUE(is_kept[i]) << i;  // cycles 1-100
  EXPECT_FALSE(is_kept[1005]);  // cycle 101
  for (int64_t i = 1090; i < 1100; ++i) EXPECT_TRUE(is_kept[i]) << i;  // cycle 110
  for (int64_t event : {1535, 1775}) {
    for (int64_t i = event - 50; i < event + 50; ++i) EXPECT_TRUE(is_kept[i]) << event << ": " << i;
  }
  EXPECT_FALSE(is_kept[1480]);  // cycle 149
  EXPECT_FALSE(is_kept[1587]);  // cycle 159
  EXPECT_FALSE(is_kept[1720]);  // cycle 173
  EXPECT_FALSE(is_kept[1830]);  // cycle 184
  for (int64_t i = kSamples - 50; i < kSamples; ++i) EXPECT_TRUE(is_kept[i]) << i;
  EXPECT_FALSE(is_kept[1940]);  // cycle 195
  EXPECT_EQ(keeper.events(), 3);
}

TEST(TelemetryKeeper, TorqueSaturationIsNotAnEvent) {
  RecordPolicy policy;
  policy.full_rate_cycles = 1;
  policy.event_window_s = 0.05;
  TelemetryKeeper keeper(policy, 1000.0);
  std::vector<hal::AxisSample> kept;
  for (int64_t i = 0; i < 2000; ++i) {
    // Saturated for 5 samples of every 10, from cycle 2 on.
    const uint32_t alerts = i >= 10 && i % 10 < 5 ? hal::kAlertTorqueSaturated : 0u;
    keeper.Add(SampleAt(i, alerts), i, i / 10 + 1, kept);
  }
  keeper.MarkEvent(kept);  // the end: the last 50 samples (cycles 196-200)
  EXPECT_EQ(keeper.events(), 1);
  // Cycles 1-100 (the schedule's first hundred), then 110, 120, ..., 190,
  // and the end's 50 (cycle 200 among them).
  EXPECT_EQ(kept.size(), 1000u + 9 * 10u + 50u);
}

}  // namespace
}  // namespace shuttle::server
