// Mid-stroke crossing detection with hysteresis.
#include "cycle_tracker.h"

#include <numeric>

namespace shuttle::server {

CycleTracker::CycleTracker(double stroke_m) : mid_m_(0.5 * stroke_m), hysteresis_m_(0.1 * stroke_m) {}

std::optional<double> CycleTracker::Add(const hal::AxisSample& sample) {
  std::optional<double> period;
  if (have_last_ && armed_ && last_.position_m < mid_m_ && sample.position_m >= mid_m_) {
    const double u = (mid_m_ - last_.position_m) / (sample.position_m - last_.position_m);
    const double t = last_.time_s + u * (sample.time_s - last_.time_s);
    if (last_crossing_s_.has_value()) {
      periods_.push_back(t - *last_crossing_s_);
      period = periods_.back();
    }
    last_crossing_s_ = t;
    armed_ = false;
  }
  if (sample.position_m < mid_m_ - hysteresis_m_) armed_ = true;
  last_ = sample;
  have_last_ = true;
  return period;
}

double CycleTracker::MeanRateHz() const {
  if (periods_.empty()) return 0.0;
  const double total = std::accumulate(periods_.begin(), periods_.end(), 0.0);
  return static_cast<double>(periods_.size()) / total;
}

}  // namespace shuttle::server
