// A sweep's points on its stream: in batches of about `batch_bytes`, or one
// per event in the per-point form. A batch also goes out when 50 ms have
// passed since the previous message (the first point goes out at once), or
// after every point when `flush_each` (executed sweeps).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

#include "shuttle/server/plan/sweep_types.h"
#include "shuttle/v1/sweep.pb.h"

namespace shuttle::server {

class SweepStream final : public SweepSink {
 public:
  SweepStream(const std::function<bool(const v1::SweepEvent&)>& send, uint64_t total,
              bool per_point, size_t batch_bytes, bool flush_each)
      : send_(send),
        total_(total),
        per_point_(per_point),
        batch_bytes_(batch_bytes),
        flush_each_(flush_each) {}

  bool Add(SweepPoint&& point) override;
  bool FlushIfDue() override { return Due() ? Flush() : true; }
  bool Flush() override;

 private:
  static constexpr std::chrono::milliseconds kMaxWait{50};

  // Nothing sent yet, or kMaxWait since the last message.
  bool Due() const {
    return !sent_any_ || std::chrono::steady_clock::now() - last_sent_ >= kMaxWait;
  }
  bool SendEvent(v1::SweepEvent event);

  const std::function<bool(const v1::SweepEvent&)>& send_;
  const uint64_t total_;
  const bool per_point_;
  const size_t batch_bytes_;
  const bool flush_each_;
  uint64_t done_ = 0;
  v1::SweepEvent batch_;
  size_t bytes_ = 0;
  bool sent_any_ = false;
  std::chrono::steady_clock::time_point last_sent_;
};

}  // namespace shuttle::server
