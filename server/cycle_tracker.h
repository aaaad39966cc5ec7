// Counts cycles in streamed telemetry and times them, as one reads a scope:
// the period is the time between successive outward crossings of mid-stroke
// (interpolated between samples), so it needs no knowledge of the command.
#pragma once

#include <optional>
#include <vector>

#include "shuttle/hal/axis.h"

namespace shuttle::server {

class CycleTracker {
 public:
  // `stroke_m` [m] is the one-way stroke; crossings use a hysteresis of 10 % of it.
  explicit CycleTracker(double stroke_m);

  // Feeds one sample; returns the period [s] of a cycle that just completed.
  std::optional<double> Add(const hal::AxisSample& sample);

  // The mean measured cycle rate [Hz] over the completed cycles; 0 if none.
  double MeanRateHz() const;
  int cycles() const { return static_cast<int>(periods_.size()); }

 private:
  double mid_m_;
  double hysteresis_m_;
  bool armed_ = true;  // below mid - hysteresis since the last crossing
  bool have_last_ = false;
  hal::AxisSample last_;
  std::optional<double> last_crossing_s_;
  std::vector<double> periods_;
};

}  // namespace shuttle::server
