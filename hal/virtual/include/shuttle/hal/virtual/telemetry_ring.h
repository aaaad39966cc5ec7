// A fixed-capacity FIFO of telemetry samples between the simulation thread
// and ReadTelemetry, allocated once: pushing never allocates. When full,
// PushOverwrite drops the oldest sample (and counts it); Push refuses, so
// that the accelerated clock can wait for the reader instead.
// Not thread-safe; its owner locks around it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "shuttle/hal/axis.h"

namespace shuttle::hal::virtual_stage {

class TelemetryRing {
 public:
  // `capacity` [samples] >= 1.
  explicit TelemetryRing(size_t capacity);

  // Appends `sample` unless full; returns whether it did.
  bool Push(const AxisSample& sample);
  // Appends `sample`, dropping (and counting) the oldest when full.
  void PushOverwrite(const AxisSample& sample);
  // Moves up to `max_samples` of the oldest samples to the end of `out`;
  // returns how many.
  size_t Drain(std::vector<AxisSample>& out, size_t max_samples);
  // Empties the ring and resets the drop count.
  void Clear();

  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == slots_.size(); }
  size_t size() const { return size_; }
  size_t capacity() const { return slots_.size(); }
  int64_t dropped() const { return dropped_; }  // since the last Clear

 private:
  std::vector<AxisSample> slots_;
  size_t head_ = 0;  // index of the oldest sample
  size_t size_ = 0;
  int64_t dropped_ = 0;
};

}  // namespace shuttle::hal::virtual_stage
