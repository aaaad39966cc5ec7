// Tests of the drive's per-move timing through the fake drive: what
// Describe reports before and after Enable, the fall-back per field when a
// read fails or is not finite, and move-done timeouts that take the drive's
// MovePosnDurationMsec as it is (it already holds the RAS delay and the
// Move Done time constant).
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "axis_test_support.h"
#include "fake_clearpath_node.h"
#include "gtest/gtest.h"
#include "shuttle/hal/clearpath/clearpath_axis.h"
#include "shuttle/hal/clearpath/clearpath_error.h"

namespace shuttle::hal::clearpath::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A config whose timing values differ from every value the drives here report.
ClearPathAxisConfig TimingConfig() {
  ClearPathAxisConfig config = TestConfig();
  config.ras_delay_ms = 3.0;
  config.move_done_verify_ms = 10.0;
  config.in_range_window_counts = 10.0;
  return config;
}

// A drive whose timing settings are 7.5 ms (RAS code 5), 4 ms and 25 counts.
std::shared_ptr<FakeDrive> TimedDrive() {
  auto drive = std::make_shared<FakeDrive>();
  drive->set_jerk_limit_code(5);
  drive->set_jerk_limit_delay_ms(7.5);
  drive->set_move_done_verify_ms(4.0);
  drive->set_in_range_window_counts(25.0);
  return drive;
}

void ExpectConfigured(const DriveTiming& timing) {
  EXPECT_EQ(timing.ras_delay_ms, 3.0);
  EXPECT_EQ(timing.move_done_verify_ms, 10.0);
  EXPECT_EQ(timing.in_range_window_counts, 10.0);
  EXPECT_EQ(timing.source, "configured");
}

TEST(ClearPathAxisTimingTest, DescribeBeforeEnableGivesTheConfiguredTiming) {
  auto drive = TimedDrive();
  std::unique_ptr<ClearPathAxis> axis = MakeAxis(drive, TimingConfig());
  ASSERT_NE(axis, nullptr);
  ExpectConfigured(axis->Describe().drive_timing);
  EXPECT_FALSE(axis->drive_timing_reading().ras_code.has_value());
  EXPECT_EQ(drive->timing_reads(), 0);
}

TEST(ClearPathAxisTimingTest, EnableReadsTheDrivesTimingBack) {
  auto drive = TimedDrive();
  std::unique_ptr<ClearPathAxis> axis = MakeAxis(drive, TimingConfig());
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->Enable().ok());
  const DriveTiming timing = axis->Describe().drive_timing;
  EXPECT_EQ(timing.ras_delay_ms, 7.5);
  EXPECT_EQ(timing.move_done_verify_ms, 4.0);
  EXPECT_EQ(timing.in_range_window_counts, 25.0);
  EXPECT_EQ(timing.source, "read from the drive at enable");
  const ClearPathTimingReading reading = axis->drive_timing_reading();
  ASSERT_TRUE(reading.ras_code.has_value());
  EXPECT_EQ(*reading.ras_code, 5u);
  EXPECT_EQ(reading.ras_delay_ms, 7.5);

  // Disabling keeps what was read; the next Enable reads the drive again.
  ASSERT_TRUE(axis->Disable().ok());
  EXPECT_EQ(axis->Describe().drive_timing.ras_delay_ms, 7.5);
  drive->set_jerk_limit_delay_ms(12.0);
  ASSERT_TRUE(axis->Enable().ok());
  EXPECT_EQ(axis->Describe().drive_timing.ras_delay_ms, 12.0);
}

TEST(ClearPathAxisTimingTest, ANonFiniteOrFailedReadFallsBackPerField) {
  auto drive = TimedDrive();
  drive->set_move_done_verify_ms(kNaN);
  drive->ThrowOnNext(NodeMethod::kInRangeWindowCounts,
                     InjectedThrow{ThrowKind::kDriveError, sfnd_error::kParamRange});
  std::unique_ptr<ClearPathAxis> axis = MakeAxis(drive, TimingConfig());
  ASSERT_NE(axis, nullptr);
  // A failed timing read does not fail the enable.
  ASSERT_TRUE(axis->Enable().ok());
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kReady);
  const DriveTiming timing = axis->Describe().drive_timing;
  EXPECT_EQ(timing.ras_delay_ms, 7.5);             // read
  EXPECT_EQ(timing.move_done_verify_ms, 10.0);     // NaN read: configured
  EXPECT_EQ(timing.in_range_window_counts, 10.0);  // read threw: configured
  EXPECT_EQ(timing.source,
            "read from the drive at enable; configured: move_done_verify_ms, "
            "in_range_window_counts");
  EXPECT_EQ(drive->timing_reads(), 4);  // the failed read did not stop the others
}

// A value the planner would refuse (a window of 0 counts, RAS past 60 ms)
// is not taken: every later prediction on the axis would fail on it.
TEST(ClearPathAxisTimingTest, AReadOutsideThePlannersRangeStaysConfigured) {
  auto drive = TimedDrive();
  drive->set_jerk_limit_delay_ms(80.0);
  drive->set_in_range_window_counts(0.0);
  std::unique_ptr<ClearPathAxis> axis = MakeAxis(drive, TimingConfig());
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->Enable().ok());
  const DriveTiming timing = axis->Describe().drive_timing;
  EXPECT_EQ(timing.ras_delay_ms, TimingConfig().ras_delay_ms);
  EXPECT_EQ(timing.in_range_window_counts, TimingConfig().in_range_window_counts);
  EXPECT_EQ(timing.source,
            "read from the drive at enable; configured: ras_delay_ms, in_range_window_counts");
}

TEST(ClearPathAxisTimingTest, NoUsableReadAtAllStaysConfigured) {
  auto drive = TimedDrive();
  drive->set_jerk_limit_delay_ms(std::numeric_limits<double>::infinity());
  drive->set_move_done_verify_ms(-1.0);
  drive->set_in_range_window_counts(kNaN);
  std::unique_ptr<ClearPathAxis> axis = MakeAxis(drive, TimingConfig());
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->Enable().ok());
  ExpectConfigured(axis->Describe().drive_timing);
}

TEST(ClearPathAxisTimingTest, WithoutReadingTheDriveIsNotAsked) {
  auto drive = TimedDrive();
  ClearPathAxisConfig config = TimingConfig();
  config.read_jerk_limit_delay = false;
  std::unique_ptr<ClearPathAxis> axis = MakeAxis(drive, config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->Enable().ok());
  ExpectConfigured(axis->Describe().drive_timing);
  EXPECT_EQ(drive->timing_reads(), 0);
}

// The timeout of a move that never reports done tells what it waited for:
// factor * (MovePosnDurationMsec + dwell + move_done_delay_ms) + margin. The
// fake's MovePosnDurationMsec is 2 ms of motion + 7.5 ms RAS delay + 4 ms
// Move Done time constant = 13.5 ms; the dwell is 2 ms, the user's extra
// delay 5 ms, the factor 2, the margin 10 ms: 2 * 20.5 + 10 = 51 ms. Adding
// the RAS delay (7.5 ms) once more would give 2 * 28 + 10 = 66 ms.
TEST(ClearPathAxisTimingTest, MoveDoneTimeoutDoesNotAddTheDrivesDelaysAgain) {
  auto drive = TimedDrive();
  drive->SetNeverDone(true);
  ClearPathAxisConfig config = TimingConfig();
  config.move_done_timeout_factor = 2.0;
  config.move_done_timeout_margin_ms = 10.0;
  config.move_done_delay_ms = 5.0;
  config.host_watchdog_ms = 0.0;  // only the move-done timeout may end this move
  std::unique_ptr<ClearPathAxis> axis = MakeAxis(drive, config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->Enable().ok());
  ASSERT_TRUE(axis->StartMove(TestMove(1, 2.0)).ok());
  ASSERT_TRUE(WaitForMotionEnd(*axis));
  const AxisStatus status = axis->ReadStatus();
  EXPECT_EQ(status.state, AxisState::kFaulted);
  EXPECT_NE(status.fault.find("did not report done within 51ms"), std::string::npos)
      << status.fault;
}

}  // namespace
}  // namespace shuttle::hal::clearpath::testing
