// The one telemetry channel of an axis: a fixed-capacity FIFO of samples
// between the backend that measures them and ReadTelemetry, allocated once
// (pushing never allocates). What a full channel does is the backend's
// choice (TelemetryOverflow); Axis applies it, this class only stores.
// Not thread-safe; Axis locks around it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "shuttle/hal/axis_sample.h"

namespace shuttle::hal {

enum class TelemetryOverflow {
  // The producer waits for room (a simulation on an accelerated clock: a
  // slow reader slows the motion instead of losing samples). A stop ends
  // the wait.
  kBackpressure,
  // The oldest sample is dropped and counted (hardware: the motion never
  // waits for its reader).
  kDropOldest,
};

struct TelemetryChannelOptions {
  size_t capacity_samples = 100000;  // [samples] >= 1 (0 is taken as 1)
  TelemetryOverflow overflow = TelemetryOverflow::kDropOldest;
};

class TelemetryChannel {
 public:
  explicit TelemetryChannel(const TelemetryChannelOptions& options);

  // Appends `sample` unless full; returns whether it did.
  bool Push(const AxisSample& sample);
  // Appends `sample`, dropping (and counting) the oldest when full.
  void PushOverwrite(const AxisSample& sample);
  // Moves up to `max_samples` of the oldest samples to the end of `out`;
  // returns how many.
  size_t Drain(std::vector<AxisSample>& out, size_t max_samples);
  // Empties the channel and resets the drop count.
  void Clear();

  TelemetryOverflow overflow() const { return overflow_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == slots_.size(); }
  size_t size() const { return size_; }
  size_t capacity() const { return slots_.size(); }
  int64_t dropped() const { return dropped_; }  // since the last Clear

 private:
  TelemetryOverflow overflow_;
  std::vector<AxisSample> slots_;
  size_t head_ = 0;  // index of the oldest sample
  size_t size_ = 0;
  int64_t dropped_ = 0;
};

}  // namespace shuttle::hal
