// One cycle of an integrated servo running vendor settings, as the axis
// really moves (vendor.h's prediction): out at min(a_cmd, drive envelope),
// cruise at the velocity limit, brake at min(a_cmd, braking envelope), rest
// through the drive's per-move overhead and the dwell, then back. The
// motor torque column is I_eff alpha plus friction; at rest it is 0 (a
// horizontal stage holds no load). It feeds the thermal and energy checks
// of settings (a recommendation, a duty search) and the plot of a max-rate
// plan's moves.
#pragma once

#include "shuttle/planner/envelope.h"
#include "shuttle/planner/trajectory.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {

// Samples `samples` + 1 uniform instants of one cycle of `settings` over
// `angle_rad` [rad] one way on `envelope` (the last closes the cycle),
// with `prediction` = PredictVendorCycle(envelope, angle_rad, settings).
// Positions are from the start, in metres (`metres_per_rad`).
SampledTrajectory SampleVendorCycle(const TorqueEnvelope& envelope, double metres_per_rad,
                                    double angle_rad, const VendorSettings& settings,
                                    const VendorPrediction& prediction, int samples);

}  // namespace shuttle::planner

namespace shuttle::planner {

// [counts] The following error the axis may have before the drive shuts
// down, when the request gives none: the virtual stage's default (its
// config's tracking_limit_counts; set a ClearPath axis's own in the plan).
inline constexpr double kDefaultTrackingLimitCounts = 3200.0;

// The largest following error [rad] (commanded minus tracked position) of
// one move of `settings` over `angle_rad` as the prediction models the
// axis: it follows min(a_cmd, envelope) and never catches up beyond the
// velocity limit (a real servo's catch-up and the RAS smoothing are left
// out; so it is an upper estimate of a lag that stays, a lower one of any
// overshoot). 0 when the envelope follows the command.
double MaxFollowingErrorRad(const TorqueEnvelope& envelope, double angle_rad,
                            const VendorSettings& settings, const VendorPrediction& prediction);

}  // namespace shuttle::planner
