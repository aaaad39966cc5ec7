// The measured cycle rate of a reciprocating motion, read off its telemetry
// the way one reads it off a scope: from reversal to reversal, never from
// what was commanded. Serves every backend (virtual, ClearPath, ...).
//
// How a reversal is found: the velocity (AxisSample::velocity_m_s, or the
// position's finite differences when a backend reports no velocity) goes
// through a Schmitt trigger with thresholds +/- h, h = hysteresis_fraction
// times the largest |velocity| of the record. An "out" state (v > +h)
// followed by a "back" state (v < -h) is one top reversal; its time is
// where the velocity passes -h (linearly interpolated between samples).
// Each cycle (out and back) has exactly one top reversal, taken at the same
// point of the motion every cycle, so the difference of successive ones is
// one period whatever the dwell, the settling or the move-done delay.
//
// What is skipped: everything before the first top reversal (the first
// partial cycle: the run-up from rest and the first out-stroke) and after
// the last one (the final return, which no further reversal closes). A
// record of N full cycles therefore yields N - 1 periods.
#pragma once

#include <vector>

#include "shuttle/hal/axis.h"

namespace shuttle::hal {

struct CycleMeterOptions {
  /// [-] Trigger threshold as a share of the peak |velocity|, in (0, 1).
  double hysteresis_fraction = 0.1;
};

struct CycleMeasurement {
  std::vector<double> reversal_times_s;  // [s] top reversals, axis clock
  std::vector<double> periods_s;         // [s] one per pair of successive reversals
  double mean_period_s = 0.0;            // [s] mean of periods_s; 0 when there is none
  double mean_rate_hz = 0.0;             // [Hz] 1 / mean_period_s; 0 when there is no period
  double peak_speed_m_s = 0.0;           // [m/s] the largest |velocity| seen
};

// Measures the cycle periods and the mean cycle rate of `samples` (in time
// order, one motion). Fewer than two top reversals give no period and a
// rate of 0.
CycleMeasurement MeasureCycles(const std::vector<AxisSample>& samples,
                               const CycleMeterOptions& options = {});

}  // namespace shuttle::hal
