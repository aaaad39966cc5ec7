// RunOrderedChunks: every chunk once, consumed in index order, never more
// than the window computed ahead, an early stop waits for running work.
#include "shuttle/server/plan/ordered_chunks.h"

#include <atomic>
#include <chrono>
#include <random>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace shuttle::server {
namespace {

TEST(OrderedChunks, EveryChunkOnceInIndexOrderWithinTheWindow) {
  RequestPool pool(3, 64);
  for (const int helpers : {0, 1, 3}) {
    OrderedChunksOptions options;
    options.chunks = 500;
    options.window = 5;
    options.helpers = helpers;
    std::atomic<int> computed{0}, consumed{0}, max_ahead{0};
    std::vector<std::atomic<int>> times(options.chunks);
    std::vector<size_t> order;
    const size_t n = RunOrderedChunks<size_t>(
        &pool, options,
        [&](size_t index) {
          ++times[index];
          const int ahead = ++computed - consumed.load();
          int seen = max_ahead.load();
          while (ahead > seen && !max_ahead.compare_exchange_weak(seen, ahead)) {
          }
          // Uneven work, so helpers finish out of order.
          std::this_thread::sleep_for(std::chrono::microseconds((index * 7919) % 50));
          return index;
        },
        [&](size_t&& index) {
          order.push_back(index);
          ++consumed;
          return true;
        });
    EXPECT_EQ(n, options.chunks) << helpers;
    ASSERT_EQ(order.size(), options.chunks);
    for (size_t i = 0; i < order.size(); ++i) {
      EXPECT_EQ(order[i], i) << helpers;
      EXPECT_EQ(times[i].load(), 1) << "chunk " << i << " computed once";
    }
    // Computed and not consumed: the window, plus the one being handed over.
    EXPECT_LE(max_ahead.load(), static_cast<int>(options.window) + 1) << helpers;
  }
}

TEST(OrderedChunks, AnEarlyStopComputesNoMoreAndWaitsForRunningWork) {
  RequestPool pool(2, 64);
  OrderedChunksOptions options;
  options.chunks = 1000;
  options.window = 4;
  options.helpers = 2;
  std::atomic<int> running{0}, computed{0};
  const size_t n = RunOrderedChunks<int>(
      &pool, options,
      [&](size_t) {
        ++running;
        ++computed;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        --running;
        return 0;
      },
      [&](int&&) { return false; });  // stop at the first chunk
  EXPECT_EQ(n, 1u);
  EXPECT_EQ(running.load(), 0) << "no compute outlives the call";
  EXPECT_LE(computed.load(), static_cast<int>(options.window) + 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_LE(computed.load(), static_cast<int>(options.window) + 1) << "queued helpers did nothing";
}

TEST(OrderedChunks, WithoutAPoolAllWorkIsInline) {
  OrderedChunksOptions options;
  options.chunks = 10;
  options.helpers = 4;  // no pool to help
  const std::thread::id caller = std::this_thread::get_id();
  bool inline_only = true;
  size_t sum = 0;
  RunOrderedChunks<size_t>(
      nullptr, options,
      [&](size_t index) {
        inline_only = inline_only && std::this_thread::get_id() == caller;
        return index;
      },
      [&](size_t&& index) {
        sum += index;
        return true;
      });
  EXPECT_TRUE(inline_only);
  EXPECT_EQ(sum, 45u);
}

TEST(OrderedChunks, NoChunks) {
  OrderedChunksOptions options;
  bool called = false;
  EXPECT_EQ(RunOrderedChunks<int>(
                nullptr, options, [&](size_t) { return called = true, 0; },
                [&](int&&) { return called = true; }),
            0u);
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace shuttle::server
