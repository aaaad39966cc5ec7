// The measured cycle rate of a reciprocating motion, read off its telemetry
// the way one reads it off a scope: from crossing to crossing, never from
// what was commanded. One meter serves every backend (virtual, ClearPath,
// ...) and every reader: the server feeds it each sample as it streams
// (CycleMeter), the tests a whole record (MeasureCycles).
//
// How a cycle is found: the position goes through a Schmitt trigger around
// mid-stroke. The trigger arms once the position is below mid - h (h =
// hysteresis_fraction times the stroke) and fires where the position next
// rises through mid (linearly interpolated between samples): one outward
// crossing per cycle, at the same point of every cycle, so the time between
// successive ones is one period whatever the dwell, the settling or the
// move-done delay. Noise smaller than h makes no crossing.
//
// What is skipped: everything before the first crossing (the run-up from
// rest) and after the last one (the final return, which no further crossing
// closes). A record of N full cycles therefore yields N - 1 periods.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "shuttle/hal/axis_sample.h"

namespace shuttle::hal {

struct CycleMeterOptions {
  /// [-] Trigger hysteresis as a share of the stroke, in (0, 0.5).
  double hysteresis_fraction = 0.1;
  /// Keep every crossing and period in the measurement (a record's
  /// analysis); false keeps the counts, the mean and the last crossing only,
  /// in constant memory (a run of 10^9 cycles).
  bool keep_history = true;
};

struct CycleMeasurement {
  std::vector<double> crossing_times_s;  // [s] outward mid-stroke crossings, axis clock (kept history)
  std::vector<double> periods_s;         // [s] one per pair of successive crossings (kept history)
  int64_t crossings = 0;                 // outward mid-stroke crossings, kept or not
  double first_crossing_s = 0.0;         // [s] the first one, axis clock
  double last_crossing_s = 0.0;          // [s] the latest one
  double mean_period_s = 0.0;            // [s] mean of periods_s; 0 when there is none
  double mean_rate_hz = 0.0;             // [Hz] 1 / mean_period_s; 0 when there is no period
  double peak_speed_m_s = 0.0;           // [m/s] the largest |velocity| seen
};

// Incremental: one sample at a time, in time order, of one motion that goes
// out from `start_position_m` [m] by `stroke_m` [m] (> 0) and back.
class CycleMeter {
 public:
  CycleMeter(double start_position_m, double stroke_m, const CycleMeterOptions& options = {});

  // Feeds one sample; returns the period [s] of a cycle it completed.
  std::optional<double> Add(const AxisSample& sample);

  const CycleMeasurement& measurement() const { return m_; }
  // Periods measured (crossings after the first).
  int64_t cycles() const { return m_.crossings > 0 ? m_.crossings - 1 : 0; }
  double mean_rate_hz() const { return m_.mean_rate_hz; }

 private:
  double mid_m_;         // [m] the trigger level
  double hysteresis_m_;  // [m] below mid by this much re-arms the trigger
  bool keep_history_;
  bool armed_ = false;
  bool have_previous_ = false;
  AxisSample previous_;
  CycleMeasurement m_;
};

// Measures a whole record (in time order, one motion): the stroke and its
// start are the record's own position range.
CycleMeasurement MeasureCycles(const std::vector<AxisSample>& samples,
                               const CycleMeterOptions& options = {});

}  // namespace shuttle::hal
