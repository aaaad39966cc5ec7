// The fixed-capacity telemetry FIFO: order, refusal when full, overwrite
// with drop counting, draining in parts.
#include "shuttle/hal/virtual/telemetry_ring.h"

#include <vector>

#include "gtest/gtest.h"

namespace shuttle::hal::virtual_stage {
namespace {

AxisSample At(double t) {
  AxisSample s;
  s.time_s = t;
  return s;
}

TEST(TelemetryRing, KeepsOrderAcrossTheWrap) {
  TelemetryRing ring(4);
  std::vector<AxisSample> out;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(ring.Push(At(i)));
  EXPECT_EQ(ring.Drain(out, 2), 2u);
  for (int i = 3; i < 6; ++i) EXPECT_TRUE(ring.Push(At(i)));
  EXPECT_TRUE(ring.full());
  EXPECT_EQ(ring.Drain(out, 100), 4u);
  ASSERT_EQ(out.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i].time_s, i);
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.dropped(), 0);
}

TEST(TelemetryRing, PushRefusesWhenFull) {
  TelemetryRing ring(2);
  EXPECT_TRUE(ring.Push(At(0)));
  EXPECT_TRUE(ring.Push(At(1)));
  EXPECT_FALSE(ring.Push(At(2)));
  EXPECT_EQ(ring.size(), 2u);
  EXPECT_EQ(ring.dropped(), 0);
}

TEST(TelemetryRing, OverwriteDropsTheOldestAndCounts) {
  TelemetryRing ring(3);
  for (int i = 0; i < 10; ++i) ring.PushOverwrite(At(i));
  EXPECT_EQ(ring.dropped(), 7);
  std::vector<AxisSample> out;
  ring.Drain(out, 10);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.front().time_s, 7);
  EXPECT_EQ(out.back().time_s, 9);
  ring.Clear();
  EXPECT_EQ(ring.dropped(), 0);
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage
