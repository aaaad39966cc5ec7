// The bounded telemetry FIFO.
#include "shuttle/hal/clearpath/telemetry_buffer.h"

#include <algorithm>
#include <cstddef>

namespace shuttle::hal::clearpath {

TelemetryBuffer::TelemetryBuffer(size_t capacity) : capacity_(std::max<size_t>(capacity, 1)) {}

void TelemetryBuffer::Push(const AxisSample& sample) {
  if (samples_.size() >= capacity_) {
    samples_.pop_front();
    ++dropped_;
  }
  samples_.push_back(sample);
}

size_t TelemetryBuffer::Drain(std::vector<AxisSample>& out, size_t max_samples) {
  const size_t n = std::min(max_samples, samples_.size());
  out.insert(out.end(), samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(n));
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(n));
  return n;
}

void TelemetryBuffer::Clear() {
  samples_.clear();
  dropped_ = 0;
}

}  // namespace shuttle::hal::clearpath
