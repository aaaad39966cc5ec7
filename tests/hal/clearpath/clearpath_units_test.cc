// Tests of the counts/rpm/% <-> m, m/s, N m conversions (hand-computed).
#include "gtest/gtest.h"
#include "shuttle/hal/clearpath/units.h"

namespace shuttle::hal::clearpath {
namespace {

// 6400 counts/rev, 5 mm lead, 5.65 N m at 100 %.
const ClearPathUnits kUnits(6400.0, 0.005, 5.65);

TEST(ClearPathUnitsTest, CountsToMetres) {
  EXPECT_DOUBLE_EQ(kUnits.CountsToMetres(6400.0), 0.005);
  EXPECT_DOUBLE_EQ(kUnits.CountsToMetres(3200.0), 0.0025);
  EXPECT_DOUBLE_EQ(kUnits.CountsToMetres(-1280.0), -0.001);
  EXPECT_DOUBLE_EQ(kUnits.CountsToMetres(0.0), 0.0);
}

TEST(ClearPathUnitsTest, MetresToCountsRoundsToTheNearestCount) {
  EXPECT_EQ(kUnits.MetresToCounts(0.30), 384000);
  EXPECT_EQ(kUnits.MetresToCounts(0.0025), 3200);
  EXPECT_EQ(kUnits.MetresToCounts(-0.001), -1280);
  // One count is 0.78125 um: 0.6 count rounds up, 0.4 count rounds down.
  EXPECT_EQ(kUnits.MetresToCounts(0.6 * 0.78125e-6), 1);
  EXPECT_EQ(kUnits.MetresToCounts(0.4 * 0.78125e-6), 0);
}

TEST(ClearPathUnitsTest, RoundTripsCounts) {
  for (int64_t counts : {1, 999, 1000, 123456, -77}) {
    EXPECT_EQ(kUnits.MetresToCounts(kUnits.CountsToMetres(static_cast<double>(counts))), counts);
  }
}

TEST(ClearPathUnitsTest, RpmToMetresPerSecondAndBack) {
  // 600 rpm = 10 rev/s = 50 mm/s at 5 mm/rev.
  EXPECT_DOUBLE_EQ(kUnits.RpmToMetresPerSecond(600.0), 0.05);
  EXPECT_DOUBLE_EQ(kUnits.MetresPerSecondToRpm(0.05), 600.0);
  EXPECT_DOUBLE_EQ(kUnits.RpmToMetresPerSecond(-3000.0), -0.25);
}

TEST(ClearPathUnitsTest, TorquePercentToNewtonMetres) {
  EXPECT_DOUBLE_EQ(kUnits.TorquePercentToNewtonMetres(100.0), 5.65);
  EXPECT_DOUBLE_EQ(kUnits.TorquePercentToNewtonMetres(50.0), 2.825);
  EXPECT_DOUBLE_EQ(kUnits.TorquePercentToNewtonMetres(-20.0), -1.13);
}

TEST(ClearPathUnitsTest, OtherResolutionAndLead) {
  const ClearPathUnits units(800.0, 0.010, 1.0);
  EXPECT_DOUBLE_EQ(units.CountsToMetres(400.0), 0.005);
  EXPECT_EQ(units.MetresToCounts(0.02), 1600);
  EXPECT_DOUBLE_EQ(units.counts_per_rev(), 800.0);
  EXPECT_DOUBLE_EQ(units.lead_m(), 0.010);
}

}  // namespace
}  // namespace shuttle::hal::clearpath
