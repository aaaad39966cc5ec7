// A motion's telemetry reduced to one row per cycle as it streams
// (CycleCompleted, execution_types.h): what a wear test watches over 10^9
// cycles in constant memory, where the raw samples are kept only sparsely.
// The cycles are the meter's (hal/cycle_meter.h): cycle k runs from its
// outward mid-stroke crossing to the next one; the last is closed by the
// motion's end.
#pragma once

#include <cstdint>
#include <optional>

#include "shuttle/hal/axis_sample.h"
#include "shuttle/hal/cycle_meter.h"
#include "shuttle/server/motion/execution_types.h"

namespace shuttle::server {

class CycleReducer {
 public:
  // A motion out from `start_position_m` [m] by `stroke_m` [m] and back;
  // its rows are numbered from `cycle_offset` + 1 (a resumed run's).
  CycleReducer(double start_position_m, double stroke_m, int64_t cycle_offset = 0);

  // Feeds one sample, in time order; returns the row of the cycle it
  // closed (the sample that crosses starts the next cycle).
  std::optional<CycleCompleted> Add(const hal::AxisSample& sample);
  // At the motion's end: the open cycle's row (period_s 0), if a cycle
  // began and `completed_cycles` (the axis's count) says it ended; each
  // later call returns nothing.
  std::optional<CycleCompleted> Finish(int64_t completed_cycles);

  int64_t rows() const { return rows_; }  // rows returned so far (this motion's)
  int64_t cycle_offset() const { return cycle_offset_; }
  double mean_rate_hz() const { return meter_.mean_rate_hz(); }  // [Hz] over closed cycles

 private:
  void Fold(const hal::AxisSample& sample);
  CycleCompleted Close(double period_s);

  hal::CycleMeter meter_;
  bool open_ = false;  // a cycle has begun (its crossing seen) and is not closed
  CycleCompleted row_;  // the open cycle so far (peaks; the rms_* fields hold sums of squares)
  int64_t samples_ = 0;  // in the open cycle
  int64_t rows_ = 0;
  int64_t cycle_offset_ = 0;
};

}  // namespace shuttle::server
