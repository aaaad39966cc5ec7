// A bounded pool for request work: planning, sweeps' planning, Identify and
// run-record reads. A fixed number of threads at a lowered CPU priority and
// a bounded queue, so that no amount of request work can hold gRPC's own
// threads, which answer Stop and the other control calls inline, or take
// the CPU from them.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace shuttle::server {

// [nice] The request threads' niceness relative to the process: control
// work (gRPC's threads, executions, the axes' loops) runs at the process's.
inline constexpr int kRequestThreadNiceness = 10;

// Lowers the calling thread's CPU priority by `niceness` (Linux: per thread).
void LowerThisThreadPriority(int niceness);

class RequestPool {
 public:
  // `threads` >= 1 workers; at most `max_queued` tasks wait beyond the
  // running ones.
  RequestPool(int threads, size_t max_queued);
  ~RequestPool();  // runs what is queued, then joins
  RequestPool(const RequestPool&) = delete;
  RequestPool& operator=(const RequestPool&) = delete;

  // Queues `task`; false (and `task` is dropped) when the queue is full.
  bool TrySubmit(std::function<void()> task);
  size_t max_queued() const { return max_queued_; }
  // Tasks waiting now (a snapshot).
  size_t queued();
  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  void Work();

  const size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace shuttle::server
