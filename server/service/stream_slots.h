// The cap on concurrent streaming calls (Execute, Sweep): each holds a
// thread and a bounded buffer, so the cap bounds both. Past it a new stream
// is refused with RESOURCE_EXHAUSTED, never queued or dropped.
//
// Two kinds share the slots. Motion streams (Execute, executed sweeps) may
// take any slot; observe streams (plan-only sweeps) at most max - reserved,
// so that no amount of observe-role work can deny an operator's motion.
#pragma once

#include <mutex>
#include <string>

namespace shuttle::server {

enum class StreamKind { kMotion, kObserve };

class StreamSlots {
 public:
  // `max_streams` in all, of which `motion_reserve` only motion streams take.
  explicit StreamSlots(int max_streams, int motion_reserve = 0)
      : max_(max_streams), reserve_(motion_reserve) {}
  // Takes a slot of `kind`; false when that kind has none left.
  bool TryTake(StreamKind kind) {
    std::lock_guard<std::mutex> lock(mu_);
    if (used_ >= max_ || (kind == StreamKind::kObserve && observe_ >= max_ - reserve_)) {
      return false;
    }
    ++used_;
    if (kind == StreamKind::kObserve) ++observe_;
    return true;
  }
  void Give(StreamKind kind) {
    std::lock_guard<std::mutex> lock(mu_);
    --used_;
    if (kind == StreamKind::kObserve) --observe_;
  }
  // Turns a held slot of `from` into one of `to`; false (nothing changes)
  // when `to` has no room.
  bool TryMove(StreamKind from, StreamKind to) {
    std::lock_guard<std::mutex> lock(mu_);
    if (from == to) return true;
    if (to == StreamKind::kObserve) {
      if (observe_ >= max_ - reserve_) return false;
      ++observe_;
    } else {
      --observe_;
    }
    return true;
  }
  // Why TryTake(kind) failed, naming the limits.
  std::string RefusalMessage(StreamKind kind) const {
    if (kind == StreamKind::kObserve) {
      return "the server already serves its limit of " + std::to_string(max_ - reserve_) +
             " plan-only streams (limits.max_streams " + std::to_string(max_) + " less " +
             "limits.motion_stream_reserve " + std::to_string(reserve_) +
             ", kept for Execute and executed sweeps); retry when one has ended";
    }
    return "the server already serves its limit of " + std::to_string(max_) +
           " streams (limits.max_streams); retry when one has ended";
  }
  int max() const { return max_; }
  int used() const {
    std::lock_guard<std::mutex> lock(mu_);
    return used_;
  }

 private:
  const int max_;
  const int reserve_;
  mutable std::mutex mu_;
  int used_ = 0;
  int observe_ = 0;  // of used_
};

}  // namespace shuttle::server
