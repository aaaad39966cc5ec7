// Tests of the reciprocating move sequence, the dwell the drive takes and
// the move-done timeout.
#include <cmath>
#include <cstdint>
#include <limits>

#include "gtest/gtest.h"
#include "shuttle/hal/clearpath/move_sequence.h"

namespace shuttle::hal::clearpath {
namespace {

VendorMove Move(int64_t counts, int cycles, double dwell_ms) {
  VendorMove move;
  move.distance_counts = counts;
  move.vel_limit_rpm = 1000.0;
  move.acc_limit_rpm_s = 10000.0;
  move.dwell_ms = dwell_ms;
  move.cycles = cycles;
  return move;
}

TEST(MoveSequenceTest, NCyclesAreTwoNMovesOutThenBack) {
  const VendorMove move = Move(1234, 3, 1.0);
  ASSERT_EQ(MoveCount(move), 6);
  for (int64_t i = 0; i < MoveCount(move); ++i) {
    const PlannedMove planned = PlannedMoveAt(move, i);
    EXPECT_EQ(planned.index, i);
    EXPECT_EQ(planned.counts, i % 2 == 0 ? 1234 : -1234) << i;
    EXPECT_TRUE(planned.dwell) << i;
    EXPECT_EQ(planned.cycle, i / 2) << i;
    EXPECT_EQ(planned.ends_cycle, i % 2 == 1) << i;
  }
}

TEST(MoveSequenceTest, NoDwellFlagWithoutDwell) {
  const VendorMove move = Move(10, 1, 0.0);
  EXPECT_FALSE(PlannedMoveAt(move, 0).dwell);
  EXPECT_FALSE(PlannedMoveAt(move, 1).dwell);
}

TEST(MoveSequenceTest, ManyCyclesDoNotOverflow) {
  const VendorMove move = Move(5, 1000000, 1.0);
  EXPECT_EQ(MoveCount(move), 2000000);
  const PlannedMove last = PlannedMoveAt(move, 1999999);
  EXPECT_EQ(last.counts, -5);
  EXPECT_EQ(last.cycle, 999999);
  EXPECT_TRUE(last.ends_cycle);
}

TEST(MoveSequenceTest, DistanceMustFitTheDrivesMoveCommand) {
  const int64_t max = std::numeric_limits<int32_t>::max();
  EXPECT_TRUE(ValidateForDrive(Move(max, 1, 0.0)).ok());
  const absl::Status status = ValidateForDrive(Move(max + 1, 1, 0.0));
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_NE(status.message().find("distance_counts = 2147483648"), absl::string_view::npos)
      << status;
}

TEST(MoveSequenceTest, DriveDwellIsWholeMilliseconds) {
  EXPECT_EQ(DriveDwellMs(1.0), 1u);
  EXPECT_EQ(DriveDwellMs(1.4), 1u);
  EXPECT_EQ(DriveDwellMs(1.6), 2u);
  EXPECT_EQ(DriveDwellMs(0.0), 0u);
  EXPECT_EQ(DriveDwellMs(-3.0), 0u);
  EXPECT_EQ(DriveDwellMs(std::nan("")), 0u);
}

// The move's extra per-move delay is commanded as dwell: the drive waits
// both after each move, so a move with only a delay still dwells.
TEST(MoveSequenceTest, TheExtraPerMoveDelayIsDweltWithTheDwell) {
  VendorMove move = Move(10, 1, 1.0);
  move.move_done_delay_ms = 50.0;
  EXPECT_EQ(DriveDwellMs(move), 51u);
  move.dwell_ms = 0.0;
  EXPECT_EQ(DriveDwellMs(move), 50u);
  EXPECT_TRUE(PlannedMoveAt(move, 0).dwell);
  move.move_done_delay_ms = 0.0;
  EXPECT_FALSE(PlannedMoveAt(move, 0).dwell);
}

TEST(MoveSequenceTest, MoveDoneTimeoutIsFactorTimesExpectedPlusMargin) {
  // 1.5 * (duration 100 + dwell 10 + extra delay 5) + 200 = 372.5 ms; the
  // duration is MovePosnDurationMsec's, which holds the drive's own delays.
  EXPECT_EQ(MoveDoneTimeout(100.0, 10.0, 5.0, 1.5, 200.0), absl::Microseconds(372500));
  // Negative or non-finite parts count as 0; a factor below 1 as 1.
  EXPECT_EQ(MoveDoneTimeout(-1.0, std::nan(""), 0.0, 0.5, 50.0), absl::Milliseconds(50));
  EXPECT_EQ(MoveDoneTimeout(100.0, 0.0, 0.0, 0.5, 0.0), absl::Milliseconds(100));
}

}  // namespace
}  // namespace shuttle::hal::clearpath
