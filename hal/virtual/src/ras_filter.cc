// The moving-average RAS filter of the virtual stage's command.
#include "shuttle/hal/virtual/ras_filter.h"

#include <algorithm>

namespace shuttle::hal::virtual_stage {
namespace {

bool Same(const FilteredCommand& a, const FilteredCommand& b) {
  return a.angle_rad == b.angle_rad && a.speed_rad_s == b.speed_rad_s &&
         a.acc_rad_s2 == b.acc_rad_s2;
}

}  // namespace

void RasFilter::Configure(int taps) {
  taps_ = std::max(taps, 1);
  ring_.assign(static_cast<size_t>(taps_), FilteredCommand{});
  Reset(out_);
}

void RasFilter::Reset(const FilteredCommand& value) {
  if (ring_.size() != static_cast<size_t>(taps_)) ring_.assign(static_cast<size_t>(taps_), value);
  std::fill(ring_.begin(), ring_.end(), value);
  next_ = 0;
  same_run_ = taps_;
  pushes_since_sum_ = 0;
  last_raw_ = value;
  const double n = static_cast<double>(taps_);
  sum_ = {value.angle_rad * n, value.speed_rad_s * n, value.acc_rad_s2 * n};
  out_ = value;
}

const FilteredCommand& RasFilter::Push(const FilteredCommand& raw) {
  if (taps_ == 1) {
    out_ = raw;
    last_raw_ = raw;
    return out_;
  }
  same_run_ = Same(raw, last_raw_) ? same_run_ + 1 : 1;
  last_raw_ = raw;
  FilteredCommand& slot = ring_[static_cast<size_t>(next_)];
  sum_.angle_rad += raw.angle_rad - slot.angle_rad;
  sum_.speed_rad_s += raw.speed_rad_s - slot.speed_rad_s;
  sum_.acc_rad_s2 += raw.acc_rad_s2 - slot.acc_rad_s2;
  slot = raw;
  next_ = (next_ + 1) % taps_;
  // A running sum drifts by rounding: rebuild it once per window.
  if (++pushes_since_sum_ >= taps_) {
    pushes_since_sum_ = 0;
    sum_ = {};
    for (const FilteredCommand& c : ring_) {
      sum_.angle_rad += c.angle_rad;
      sum_.speed_rad_s += c.speed_rad_s;
      sum_.acc_rad_s2 += c.acc_rad_s2;
    }
  }
  if (settled()) {
    out_ = raw;  // the window holds one value: exactly it
  } else {
    const double n = static_cast<double>(taps_);
    out_ = {sum_.angle_rad / n, sum_.speed_rad_s / n, sum_.acc_rad_s2 / n};
  }
  return out_;
}

}  // namespace shuttle::hal::virtual_stage
