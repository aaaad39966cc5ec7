// Tests of the drive-timing choice: per field the value read from the drive
// when it is usable (finite, >= 0), else the configured one, and the source
// that says which.
#include <limits>

#include "gtest/gtest.h"
#include "shuttle/hal/clearpath/drive_timing.h"

namespace shuttle::hal::clearpath {
namespace {

ClearPathAxisConfig Config() {
  ClearPathAxisConfig config;
  config.ras_delay_ms = 3.0;
  config.move_done_verify_ms = 10.0;
  config.in_range_window_counts = 10.0;
  return config;
}

TEST(DriveTimingTest, ConfiguredTimingComesFromTheConfig) {
  const DriveTiming timing = ConfiguredDriveTiming(Config());
  EXPECT_EQ(timing.ras_delay_ms, 3.0);
  EXPECT_EQ(timing.move_done_verify_ms, 10.0);
  EXPECT_EQ(timing.in_range_window_counts, 10.0);
  EXPECT_EQ(timing.source, "configured");
}

TEST(DriveTimingTest, AFullReadIsTakenAsRead) {
  ClearPathTimingReading reading;
  reading.ras_delay_ms = 0.0;  // RAS off is a real reading
  reading.move_done_verify_ms = 4.0;
  reading.in_range_window_counts = 25.0;
  const DriveTiming timing = ResolveDriveTiming(Config(), reading);
  EXPECT_EQ(timing.ras_delay_ms, 0.0);
  EXPECT_EQ(timing.move_done_verify_ms, 4.0);
  EXPECT_EQ(timing.in_range_window_counts, 25.0);
  EXPECT_EQ(timing.source, "read from the drive at enable");
}

TEST(DriveTimingTest, EachUnusableFieldFallsBackAlone) {
  ClearPathTimingReading reading;  // all unread (NaN)
  reading.move_done_verify_ms = 4.0;
  DriveTiming timing = ResolveDriveTiming(Config(), reading);
  EXPECT_EQ(timing.ras_delay_ms, 3.0);
  EXPECT_EQ(timing.move_done_verify_ms, 4.0);
  EXPECT_EQ(timing.in_range_window_counts, 10.0);
  EXPECT_EQ(timing.source,
            "read from the drive at enable; configured: ras_delay_ms, in_range_window_counts");

  reading.ras_delay_ms = -2.0;
  reading.move_done_verify_ms = std::numeric_limits<double>::infinity();
  reading.in_range_window_counts = 8.0;
  timing = ResolveDriveTiming(Config(), reading);
  EXPECT_EQ(timing.ras_delay_ms, 3.0);
  EXPECT_EQ(timing.move_done_verify_ms, 10.0);
  EXPECT_EQ(timing.in_range_window_counts, 8.0);
  EXPECT_EQ(timing.source,
            "read from the drive at enable; configured: ras_delay_ms, move_done_verify_ms");
}

TEST(DriveTimingTest, NothingUsableIsConfigured) {
  const DriveTiming timing = ResolveDriveTiming(Config(), ClearPathTimingReading());
  EXPECT_EQ(timing.ras_delay_ms, 3.0);
  EXPECT_EQ(timing.move_done_verify_ms, 10.0);
  EXPECT_EQ(timing.in_range_window_counts, 10.0);
  EXPECT_EQ(timing.source, "configured");
}

}  // namespace
}  // namespace shuttle::hal::clearpath
