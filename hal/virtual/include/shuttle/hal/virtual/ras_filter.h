// The drive's RAS (Regressive Auto-Spline) jerk limiting, as the virtual
// stage simulates it: a moving average of the commanded angle, speed and
// acceleration over a window of the RAS delay (a FIR smoother, as in
// Biagiotti and Melchiorri's trajectory filters). Applied to a trapezoid it
// makes the acceleration a ramp of the window's length (jerk at most
// a_max / delay), delays the command by half the window on average, and
// ends the move exactly one window (the RAS delay) after the unfiltered
// command ended: sFoundation's Motion.JrkLimitDelay, the time RAS adds to
// every move. Teknic's own spline is not published; this filter has the
// documented delay, not necessarily the drive's shape.
//
// Speed and acceleration are averaged like the angle (a linear filter
// commutes with differentiation), so the servo's feedforward stays
// consistent with the smoothed angle. Allocates only in Configure().
#pragma once

#include <cstdint>
#include <vector>

namespace shuttle::hal::virtual_stage {

struct FilteredCommand {
  double angle_rad = 0.0;    // [rad]
  double speed_rad_s = 0.0;  // [rad/s]
  double acc_rad_s2 = 0.0;   // [rad/s^2]
};

class RasFilter {
 public:
  // `taps` >= 1: the window in servo periods (1 = no smoothing).
  void Configure(int taps);
  // Fills the window with `value` (the filter then outputs it exactly).
  void Reset(const FilteredCommand& value);
  // Feeds one period's raw command; returns the smoothed one.
  const FilteredCommand& Push(const FilteredCommand& raw);

  int taps() const { return taps_; }
  // Returns whether the whole window holds one value (the output is that
  // value exactly): the smoothed move has ended.
  bool settled() const { return same_run_ >= taps_; }
  const FilteredCommand& output() const { return out_; }

 private:
  std::vector<FilteredCommand> ring_;
  int taps_ = 1;
  int next_ = 0;            // the slot the next push overwrites (the oldest)
  int64_t same_run_ = 0;    // pushes in a row of the same raw value
  int64_t pushes_since_sum_ = 0;
  FilteredCommand last_raw_;
  FilteredCommand sum_;
  FilteredCommand out_;
};

}  // namespace shuttle::hal::virtual_stage
