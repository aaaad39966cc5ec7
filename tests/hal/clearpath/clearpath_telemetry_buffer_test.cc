// Tests of the bounded telemetry FIFO.
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/hal/clearpath/telemetry_buffer.h"

namespace shuttle::hal::clearpath {
namespace {

AxisSample At(double t) {
  AxisSample sample;
  sample.time_s = t;
  return sample;
}

TEST(TelemetryBufferTest, DrainsOldestFirstUpToTheLimit) {
  TelemetryBuffer buffer(10);
  for (int i = 0; i < 5; ++i) buffer.Push(At(i));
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

TEST(TelemetryBufferTest, DropsAndCountsTheOldestWhenFull) {
  TelemetryBuffer buffer(3);
  for (int i = 0; i < 7; ++i) buffer.Push(At(i));
  EXPECT_EQ(buffer.size(), 3u);
  EXPECT_EQ(buffer.dropped(), 4);
  std::vector<AxisSample> out;
  buffer.Drain(out, 10);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].time_s, 4);
  EXPECT_EQ(out[2].time_s, 6);
}

TEST(TelemetryBufferTest, ClearEmptiesAndResetsDrops) {
  TelemetryBuffer buffer(1);
  buffer.Push(At(0));
  buffer.Push(At(1));
  EXPECT_EQ(buffer.dropped(), 1);
  buffer.Clear();
  EXPECT_TRUE(buffer.empty());
  EXPECT_EQ(buffer.dropped(), 0);
}

TEST(TelemetryBufferTest, CapacityIsAtLeastOne) {
  TelemetryBuffer buffer(0);
  EXPECT_EQ(buffer.capacity(), 1u);
  buffer.Push(At(0));
  EXPECT_EQ(buffer.size(), 1u);
}

}  // namespace
}  // namespace shuttle::hal::clearpath
