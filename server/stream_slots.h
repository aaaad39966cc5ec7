// The cap on concurrent streaming calls (Execute, Sweep): each holds a
// thread and a bounded buffer, so the cap bounds both. Past it a new stream
// is refused with RESOURCE_EXHAUSTED, never queued or dropped.
#pragma once

#include <atomic>

namespace shuttle::server {

class StreamSlots {
 public:
  explicit StreamSlots(int max_streams) : max_(max_streams) {}
  // Takes a slot; false when all are taken.
  bool TryTake() {
    int now = used_.load();
    while (now < max_) {
      if (used_.compare_exchange_weak(now, now + 1)) return true;
    }
    return false;
  }
  void Give() { used_.fetch_sub(1); }
  int max() const { return max_; }
  int used() const { return used_.load(); }

 private:
  const int max_;
  std::atomic<int> used_{0};
};

}  // namespace shuttle::server
