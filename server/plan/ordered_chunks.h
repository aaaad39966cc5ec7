// Chunks of a job computed in parallel on the request pool (and on the
// calling thread), consumed in index order, with at most `window` chunks
// computed ahead of the consumer: the memory a job holds is bounded by its
// window, however long it is, and its order is its index order however the
// pool schedules it.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "shuttle/server/service/request_pool.h"

namespace shuttle::server {

struct OrderedChunksOptions {
  size_t chunks = 0;  // the job's chunks, [0, chunks)
  size_t window = 8;  // >= 1: chunks computed and not yet consumed, at most
  int helpers = 0;    // pool tasks working beside the calling thread, at most
};

// Computes every chunk with `compute(index)` and hands the results to
// `consume` in index order, on the calling thread. Stops early when
// `consume` returns false. `pool` may be null (then all work is inline);
// a full pool queue only means less help. Returns the chunks consumed.
// `compute` runs concurrently with itself (different indices) and must not
// throw; it is never called after RunOrderedChunks returns.
template <typename Chunk>
size_t RunOrderedChunks(RequestPool* pool, const OrderedChunksOptions& options,
                        std::function<Chunk(size_t)> compute,
                        const std::function<bool(Chunk&&)>& consume) {
  struct State {
    std::mutex mutex;
    std::condition_variable changed;
    std::vector<std::optional<Chunk>> ring;  // chunk i at i % window
    size_t next_claim = 0;
    size_t consumed = 0;
    size_t running = 0;  // compute calls in progress (pool and inline)
    size_t helpers = 0;  // pool tasks queued or working
    bool abandoned = false;
    size_t chunks = 0, window = 1;
    std::function<Chunk(size_t)> compute;

    // Under `mutex`: the next chunk to compute, if the window has room.
    bool Claim(size_t& index) {
      if (abandoned || next_claim >= std::min(chunks, consumed + window)) return false;
      index = next_claim++;
      ++running;
      return true;
    }
    // Computes a claimed chunk without the lock and stores it.
    void ComputeAndStore(std::unique_lock<std::mutex>& lock, size_t index) {
      lock.unlock();
      Chunk chunk = compute(index);
      lock.lock();
      ring[index % window] = std::move(chunk);
      --running;
      changed.notify_all();
    }
  };
  auto state = std::make_shared<State>();
  state->chunks = options.chunks;
  state->window = std::max<size_t>(options.window, 1);
  state->ring.resize(state->window);
  state->compute = std::move(compute);

  // A helper computes one chunk and ends; the consumer starts helpers as the
  // window opens, while the pool's queue has room to spare: a job never
  // takes more than a quarter of the queue, nor a pool thread for longer than
  // a chunk, from the requests queued behind it.
  const auto top_up_helpers = [&](std::unique_lock<std::mutex>&) {
    if (pool == nullptr) return;
    while (static_cast<int>(state->helpers) < options.helpers && !state->abandoned &&
           state->next_claim + state->helpers <
               std::min(state->chunks, state->consumed + state->window) &&
           pool->queued() < pool->max_queued() / 4) {
      ++state->helpers;
      const bool queued = pool->TrySubmit([state] {
        std::unique_lock<std::mutex> lock(state->mutex);
        size_t index = 0;
        if (state->Claim(index)) state->ComputeAndStore(lock, index);
        --state->helpers;
        state->changed.notify_all();
      });
      if (!queued) {
        --state->helpers;
        return;
      }
    }
  };
  // However the loop below ends (an early stop, an exception from
  // `consume`), queued helpers find the job abandoned and running computes
  // finish first, so `compute` (and what it refers to) is never used after
  // this returns; computed chunks are let go at once.
  struct Abandon {
    State& state;
    std::unique_lock<std::mutex>& lock;
    ~Abandon() {
      if (!lock.owns_lock()) lock.lock();
      state.abandoned = true;
      state.changed.wait(lock, [&] { return state.running == 0; });
      state.ring.clear();
    }
  };

  std::unique_lock<std::mutex> lock(state->mutex);
  const Abandon abandon{*state, lock};
  while (state->consumed < state->chunks) {
    top_up_helpers(lock);
    std::optional<Chunk>& slot = state->ring[state->consumed % state->window];
    if (!slot.has_value()) {
      size_t index = 0;
      if (state->Claim(index)) {
        state->ComputeAndStore(lock, index);
      } else {
        state->changed.wait(lock);
      }
      continue;
    }
    Chunk chunk = std::move(*slot);
    slot.reset();
    ++state->consumed;
    lock.unlock();
    const bool more = consume(std::move(chunk));
    lock.lock();
    if (!more) break;
  }
  return state->consumed;
}

}  // namespace shuttle::server
