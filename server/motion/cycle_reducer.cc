// Per-cycle rows from streamed telemetry.
#include "shuttle/server/motion/cycle_reducer.h"

#include <algorithm>
#include <cmath>

namespace shuttle::server {
namespace {

hal::CycleMeterOptions ConstantMemory() {
  hal::CycleMeterOptions options;
  options.keep_history = false;
  return options;
}

}  // namespace

CycleReducer::CycleReducer(double start_position_m, double stroke_m, int64_t cycle_offset)
    : meter_(start_position_m, stroke_m, ConstantMemory()), cycle_offset_(cycle_offset) {}

void CycleReducer::Fold(const hal::AxisSample& s) {
  if (samples_ == 0) {
    row_.min_position_m = s.position_m;
    row_.max_position_m = s.position_m;
  }
  row_.min_position_m = std::min(row_.min_position_m, s.position_m);
  row_.max_position_m = std::max(row_.max_position_m, s.position_m);
  row_.peak_speed_m_s = std::max(row_.peak_speed_m_s, std::fabs(s.velocity_m_s));
  row_.peak_torque_n_m = std::max(row_.peak_torque_n_m, std::fabs(s.torque_n_m));
  row_.rms_torque_n_m += s.torque_n_m * s.torque_n_m;  // the sums, until Close
  row_.rms_speed_m_s += s.velocity_m_s * s.velocity_m_s;
  row_.max_following_error_m =
      std::max(row_.max_following_error_m, std::fabs(s.commanded_position_m - s.position_m));
  row_.alerts |= s.alerts;
  ++samples_;
}

CycleCompleted CycleReducer::Close(double period_s) {
  CycleCompleted row = row_;
  row.period_s = period_s;
  row.rms_torque_n_m = samples_ > 0 ? std::sqrt(row_.rms_torque_n_m / samples_) : 0.0;
  row.rms_speed_m_s = samples_ > 0 ? std::sqrt(row_.rms_speed_m_s / samples_) : 0.0;
  open_ = false;
  ++rows_;
  return row;
}

std::optional<CycleCompleted> CycleReducer::Add(const hal::AxisSample& sample) {
  const int64_t crossings_before = meter_.measurement().crossings;
  const std::optional<double> period = meter_.Add(sample);
  std::optional<CycleCompleted> closed;
  if (meter_.measurement().crossings != crossings_before) {
    if (open_ && period.has_value()) closed = Close(*period);
    open_ = true;
    row_ = CycleCompleted{};
    row_.cycle = static_cast<int>(cycle_offset_ + rows_ + 1);
    row_.start_time_s = meter_.measurement().last_crossing_s;
    samples_ = 0;
  }
  if (open_) Fold(sample);
  return closed;
}

std::optional<CycleCompleted> CycleReducer::Finish(int64_t completed_cycles) {
  if (!open_ || completed_cycles <= rows_) return std::nullopt;
  return Close(0.0);
}

}  // namespace shuttle::server
