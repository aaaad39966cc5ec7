// The vendor move generator: trapezoid and triangle shapes, move-done on
// arrival, move-done delay and dwell, reciprocation, the stop ramp.
#include "shuttle/hal/virtual/move_generator.h"

#include <cmath>

#include "gtest/gtest.h"

namespace shuttle::hal::virtual_stage {
namespace {

constexpr double kDt = 1e-4;  // [s]

TEST(TrapezoidMove, ReachesTheVelocityLimitOnLongMoves) {
  const TrapezoidMove m(100.0, 100.0, 1000.0);  // ramps of 0.1 s over 5 rad each
  EXPECT_NEAR(m.duration_s(), 100.0 / 100.0 + 100.0 / 1000.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.peak_speed_rad_s(), 100.0);
  double x, v, a;
  m.At(0.05, x, v, a);
  EXPECT_NEAR(x, 0.5 * 1000.0 * 0.05 * 0.05, 1e-12);
  EXPECT_NEAR(v, 50.0, 1e-12);
  EXPECT_DOUBLE_EQ(a, 1000.0);
  m.At(0.5, x, v, a);
  EXPECT_NEAR(v, 100.0, 1e-12);
  EXPECT_DOUBLE_EQ(a, 0.0);
  m.At(m.duration_s() - 0.05, x, v, a);
  EXPECT_NEAR(x, 100.0 - 0.5 * 1000.0 * 0.05 * 0.05, 1e-9);
  EXPECT_DOUBLE_EQ(a, -1000.0);
  m.At(10.0, x, v, a);
  EXPECT_DOUBLE_EQ(x, 100.0);
  EXPECT_DOUBLE_EQ(v, 0.0);
}

TEST(TrapezoidMove, BecomesATriangleOnShortMoves) {
  const TrapezoidMove m(1.0, 100.0, 1000.0);
  EXPECT_NEAR(m.duration_s(), 2.0 * std::sqrt(1.0 / 1000.0), 1e-12);
  EXPECT_NEAR(m.peak_speed_rad_s(), 1000.0 * std::sqrt(1.0 / 1000.0), 1e-9);
  double x, v, a;
  m.At(0.5 * m.duration_s(), x, v, a);
  EXPECT_NEAR(x, 0.5, 1e-9);
}

// Runs `g` until it leaves `phase`, at most `limit` steps; returns the steps.
int StepsIn(MoveGenerator& g, MoveGenerator::Phase phase, bool arrived, int limit = 1000000) {
  int steps = 0;
  while (g.phase() == phase && steps < limit) {
    g.Step(arrived);
    ++steps;
  }
  return steps;
}

SequenceSettings Settings(int cycles) {
  SequenceSettings s;
  s.distance_rad = 10.0;
  s.vel_rad_s = 100.0;
  s.acc_rad_s2 = 2000.0;
  s.dwell_s = 2e-3;
  s.move_done_delay_s = 3e-3;
  s.cycles = cycles;
  return s;
}

TEST(MoveGenerator, HoldsTheNextMoveUntilTheAxisArrives) {
  MoveGenerator g(kDt);
  g.Hold(1.0);
  g.Start(Settings(1));
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kProfile);
  EXPECT_DOUBLE_EQ(g.target_rad(), 11.0);
  const int profile = StepsIn(g, MoveGenerator::Phase::kProfile, false);
  EXPECT_EQ(profile, static_cast<int>(
                         std::ceil(TrapezoidMove(10.0, 100.0, 2000.0).duration_s() / kDt - 1e-6)));
  EXPECT_DOUBLE_EQ(g.command().angle_rad, 11.0);
  EXPECT_DOUBLE_EQ(g.command().speed_rad_s, 0.0);
  // Not arrived: it waits, however long.
  EXPECT_EQ(StepsIn(g, MoveGenerator::Phase::kMoveDone, false, 5000), 5000);
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kMoveDone);
  // Arrived: the delay, then the dwell, then the way back.
  g.Step(true);
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kDoneDelay);
  const int delay = 1 + StepsIn(g, MoveGenerator::Phase::kDoneDelay, true);
  const int dwell = StepsIn(g, MoveGenerator::Phase::kDwell, true);
  EXPECT_EQ(delay, 30 + 1);  // the arriving step, then 3 ms
  EXPECT_EQ(dwell, 20);
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kProfile);
  EXPECT_DOUBLE_EQ(g.target_rad(), 1.0);
  EXPECT_EQ(g.completed_moves(), 1);
  EXPECT_FALSE(g.finished());
}

TEST(MoveGenerator, RunsAllCyclesAndEndsWhereItStarted) {
  MoveGenerator g(kDt);
  g.Hold(0.0);
  g.Start(Settings(3));
  int steps = 0;
  while (!g.finished() && steps < 1000000) {
    g.Step(true);
    ++steps;
  }
  ASSERT_TRUE(g.finished());
  EXPECT_EQ(g.completed_cycles(), 3);
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kHold);
  EXPECT_DOUBLE_EQ(g.command().angle_rad, 0.0);
}

TEST(MoveGenerator, CommandIsContinuousAndWithinTheLimits) {
  MoveGenerator g(kDt);
  g.Hold(0.0);
  g.Start(Settings(1));
  double last = g.command().angle_rad;
  while (!g.finished()) {
    g.Step(true);
    const MotionCommand& c = g.command();
    EXPECT_LE(std::fabs(c.speed_rad_s), 100.0 + 1e-9);
    EXPECT_LE(std::fabs(c.acc_rad_s2), 2000.0 + 1e-9);
    EXPECT_LE(std::fabs(c.angle_rad - last), 100.0 * kDt + 1e-9);
    last = c.angle_rad;
  }
}

TEST(MoveGenerator, RampStopDeceleratesToRest) {
  MoveGenerator g(kDt);
  g.Hold(0.0);
  g.RampStop(2.0, -50.0, 1000.0);  // 50 ms to rest, 1.25 rad further
  EXPECT_NEAR(g.target_rad(), 2.0 - 1.25, 1e-12);
  int steps = 0;
  while (!g.finished() && steps < 100000) {
    g.Step(false);
    ++steps;
  }
  EXPECT_NEAR(steps, 500, 1);
  EXPECT_NEAR(g.command().angle_rad, 0.75, 1e-12);
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kHold);
}

// The RAS filter: the smoothed command ends one RAS delay after the
// trapezoid, reaches the target exactly, and has no step in acceleration.
TEST(MoveGenerator, RasFilterEndsTheCommandOneDelayAfterTheTrapezoid) {
  for (const double ras_s : {3e-3, 10e-3}) {
    SequenceSettings s = Settings(1);
    s.ras_delay_s = ras_s;
    s.move_done_verify_s = 0.0;
    MoveGenerator g(kDt);
    g.Hold(0.0);
    g.Start(s);
    const int trapezoid = static_cast<int>(
        std::ceil(TrapezoidMove(10.0, 100.0, 2000.0).duration_s() / kDt - 1e-6));
    double last_acc = g.command().acc_rad_s2;
    double max_jerk = 0.0;
    int steps = 0;
    while ((g.phase() == MoveGenerator::Phase::kProfile ||
            g.phase() == MoveGenerator::Phase::kSmoothing) &&
           steps < 1000000) {
      g.Step(false);
      ++steps;
      max_jerk = std::max(max_jerk, std::fabs(g.command().acc_rad_s2 - last_acc) / kDt);
      last_acc = g.command().acc_rad_s2;
      EXPECT_LE(std::fabs(g.command().speed_rad_s), 100.0 + 1e-9);
    }
    EXPECT_EQ(g.phase(), MoveGenerator::Phase::kMoveDone);
    EXPECT_NEAR(steps, trapezoid + std::lround(ras_s / kDt), 1) << ras_s;
    EXPECT_DOUBLE_EQ(g.command().angle_rad, 10.0);
    EXPECT_DOUBLE_EQ(g.command().speed_rad_s, 0.0);
    // The acceleration ramps over the window: jerk a_max / delay (plus a tick's rounding).
    EXPECT_LE(max_jerk, 2000.0 / ras_s * 1.05) << ras_s;
    EXPECT_GT(max_jerk, 2000.0 / ras_s * 0.5) << ras_s;
  }
}

// Move Done: the verify timer runs only while the position is in the
// window, and restarts whenever it leaves.
TEST(MoveGenerator, MoveDoneWaitsForTheVerifyTimeInTheWindowAndRestartsOnLeavingIt) {
  SequenceSettings s = Settings(1);
  s.move_done_verify_s = 10e-3;  // 100 periods
  s.move_done_delay_s = 0.0;
  MoveGenerator g(kDt);
  g.Hold(0.0);
  g.Start(s);
  StepsIn(g, MoveGenerator::Phase::kProfile, false);
  StepsIn(g, MoveGenerator::Phase::kSmoothing, false);
  ASSERT_EQ(g.phase(), MoveGenerator::Phase::kMoveDone);
  // Out of the window: never done.
  EXPECT_EQ(StepsIn(g, MoveGenerator::Phase::kMoveDone, false, 5000), 5000);
  // In the window for 60 periods, out once, then in: the timer restarts.
  for (int i = 0; i < 60; ++i) g.Step(true);
  g.Step(false);
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kMoveDone);
  int in_window = 0;
  while (g.phase() == MoveGenerator::Phase::kMoveDone && in_window < 1000) {
    g.Step(true);
    ++in_window;
  }
  // 10 ms from the first period back in the window (101 periods: the first
  // one starts the timer), not 10 ms from the first entry.
  EXPECT_EQ(in_window, 101);
  EXPECT_EQ(g.phase(), MoveGenerator::Phase::kDwell);
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage
