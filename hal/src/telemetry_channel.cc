// The fixed-capacity telemetry channel.
#include "shuttle/hal/telemetry_channel.h"

#include <algorithm>

namespace shuttle::hal {

TelemetryChannel::TelemetryChannel(const TelemetryChannelOptions& options)
    : overflow_(options.overflow), slots_(std::max<size_t>(options.capacity_samples, 1)) {}

bool TelemetryChannel::Push(const AxisSample& sample) {
  if (full()) return false;
  slots_[(head_ + size_) % slots_.size()] = sample;
  ++size_;
  return true;
}

void TelemetryChannel::PushOverwrite(const AxisSample& sample) {
  if (full()) {
    head_ = (head_ + 1) % slots_.size();
    --size_;
    ++dropped_;
  }
  Push(sample);
}

size_t TelemetryChannel::Drain(std::vector<AxisSample>& out, size_t max_samples) {
  const size_t n = std::min(max_samples, size_);
  out.reserve(out.size() + n);
  for (size_t i = 0; i < n; ++i) {
    out.push_back(slots_[head_]);
    head_ = (head_ + 1) % slots_.size();
  }
  size_ -= n;
  if (size_ == 0) head_ = 0;
  return n;
}

void TelemetryChannel::Clear() {
  head_ = 0;
  size_ = 0;
  dropped_ = 0;
}

}  // namespace shuttle::hal
