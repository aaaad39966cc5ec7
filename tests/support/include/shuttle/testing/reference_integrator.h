// A fixed-step reference integrator (classical RK4), used only to check the
// closed forms and to benchmark against them. Nothing in the planning path
// calls it.
#pragma once

#include "shuttle/planner/envelope.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {

// Angle [rad] and speed [rad/s] after accelerating from rest on the drive
// envelope for `duration_s`, capped at the speed limit, in `steps` RK4 steps.
struct ReferenceState {
  double angle_rad = 0.0;
  double speed_rad_s = 0.0;
};
ReferenceState ReferenceFromRest(const TorqueEnvelope& envelope, double duration_s, int steps);

// The max-trajectory cycle rate [Hz] for a stroke angle [rad], by stepping
// from rest with `dt_s` until half the stroke is covered.
double ReferenceMaxRate(const TorqueEnvelope& envelope, double stroke_rad, double dt_s);

// The vendor-move time [s] (rest to rest over `stroke_rad`) under the same
// model as PredictVendorCycle, by fixed steps of `dt_s`: a braking table is
// stepped from rest, then the move steps forward until the stopping distance
// meets the remaining distance; partial steps are located by bisection.
double ReferenceVendorMoveTime(const TorqueEnvelope& envelope, double stroke_rad,
                               const VendorSettings& settings, double dt_s);

// The per-move overhead [s] of the drive timing model (drive_timing.h), by
// fixed steps of `dt_s`: the tracked move time from ReferenceVendorMoveTime;
// the RAS-smoothed command as a numerical moving average of the trapezoid;
// the lagging axis's final approach stepped back from rest on the braking
// envelope; the Move Done timer started at the first step where the command
// has ended and the farther of the two is within the window.
double ReferenceVendorOverhead(const TorqueEnvelope& envelope, double stroke_rad,
                               const VendorSettings& settings, const DriveTimingValues& timing,
                               double dt_s);

}  // namespace shuttle::planner
