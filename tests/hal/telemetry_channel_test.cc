// The axis's telemetry channel: order across the wrap, refusal when full,
// overwrite with drop counting, draining in parts and appending, clearing.
// (The ring of the virtual stage and the buffer of the ClearPath backend
// were one each before; their tests are kept here, on the one channel.)
#include "shuttle/hal/telemetry_channel.h"

#include <vector>

#include "gtest/gtest.h"

namespace shuttle::hal {
namespace {

AxisSample At(double t) {
  AxisSample s;
  s.time_s = t;
  return s;
}

TelemetryChannel Channel(size_t capacity) {
  return TelemetryChannel({capacity, TelemetryOverflow::kDropOldest});
}

TEST(TelemetryChannel, KeepsOrderAcrossTheWrap) {
  TelemetryChannel ring = Channel(4);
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

TEST(TelemetryChannel, PushRefusesWhenFull) {
  TelemetryChannel ring = Channel(2);
  EXPECT_TRUE(ring.Push(At(0)));
  EXPECT_TRUE(ring.Push(At(1)));
  EXPECT_FALSE(ring.Push(At(2)));
  EXPECT_EQ(ring.size(), 2u);
  EXPECT_EQ(ring.dropped(), 0);
}

TEST(TelemetryChannel, OverwriteDropsTheOldestAndCounts) {
  TelemetryChannel ring = Channel(3);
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

TEST(TelemetryChannel, DrainsOldestFirstUpToTheLimitAndAppends) {
  TelemetryChannel buffer = Channel(10);
  for (int i = 0; i < 5; ++i) buffer.PushOverwrite(At(i));
  std::vector<AxisSample> out = {At(-1)};
  EXPECT_EQ(buffer.Drain(out, 3), 3u);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].time_s, -1);  // appended, not replaced
  EXPECT_EQ(out[1].time_s, 0);
  EXPECT_EQ(out[3].time_s, 2);
  EXPECT_EQ(buffer.size(), 2u);
  EXPECT_EQ(buffer.Drain(out, 100), 2u);
  EXPECT_EQ(out.back().time_s, 4);
  EXPECT_TRUE(buffer.empty());
  EXPECT_EQ(buffer.Drain(out, 100), 0u);
  EXPECT_EQ(buffer.dropped(), 0);
}

TEST(TelemetryChannel, ClearEmptiesAndResetsDrops) {
  TelemetryChannel buffer = Channel(1);
  buffer.PushOverwrite(At(0));
  buffer.PushOverwrite(At(1));
  EXPECT_EQ(buffer.dropped(), 1);
  buffer.Clear();
  EXPECT_TRUE(buffer.empty());
  EXPECT_EQ(buffer.dropped(), 0);
}

TEST(TelemetryChannel, CapacityIsAtLeastOneAndThePolicyIsKept) {
  TelemetryChannel buffer({0, TelemetryOverflow::kBackpressure});
  EXPECT_EQ(buffer.capacity(), 1u);
  EXPECT_EQ(buffer.overflow(), TelemetryOverflow::kBackpressure);
  buffer.PushOverwrite(At(0));
  EXPECT_EQ(buffer.size(), 1u);
}

}  // namespace
}  // namespace shuttle::hal
