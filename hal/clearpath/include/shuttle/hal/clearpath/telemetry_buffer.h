// A bounded FIFO of telemetry samples between the axis's polling thread and
// ReadTelemetry: when full, the oldest sample is dropped and counted.
// Not thread-safe; its owner locks around it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "shuttle/hal/axis.h"

namespace shuttle::hal::clearpath {

class TelemetryBuffer {
 public:
  // `capacity` [samples] >= 1.
  explicit TelemetryBuffer(size_t capacity);

  // Appends `sample`, dropping the oldest one when full.
  void Push(const AxisSample& sample);
  // Moves up to `max_samples` of the oldest samples to the end of `out`;
  // returns how many.
  size_t Drain(std::vector<AxisSample>& out, size_t max_samples);
  // Empties the buffer and resets the drop count.
  void Clear();

  bool empty() const { return samples_.empty(); }
  size_t size() const { return samples_.size(); }
  size_t capacity() const { return capacity_; }
  int64_t dropped() const { return dropped_; }  // since the last Clear

 private:
  size_t capacity_;
  std::deque<AxisSample> samples_;
  int64_t dropped_ = 0;
};

}  // namespace shuttle::hal::clearpath
