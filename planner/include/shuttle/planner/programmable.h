// What can be programmed into an integrated servo, as the answers a plan
// recommends need it: the highest rate and the longest stroke that settings
// reach, the highest rate a fixed-rate profile keeps its stroke at, a
// settings' modelled lag in counts, and the fastest settings whose lag
// stays within a tracking limit. Each is a bracketed search (bisection) over
// the planner's own plans and predictions, on one envelope.
#pragma once

#include <functional>

#include "absl/status/statusor.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {

// [Hz] The highest rate at `stroke_m` [m] that settings can be programmed
// for: the max-rate plan's predicted rate (the drive's overhead and the
// dwell included). The plan's errors (a stroke past the travel, ...).
absl::StatusOr<double> MaxProgrammableRateHz(const StageModel& stage,
                                             const TorqueEnvelope& envelope,
                                             const ServoOptions& options, double stroke_m);

// [m] The longest stroke whose max-rate plan predicts at least `cycle_hz`
// [Hz]: to 1e-6 relative, at least two encoder counts; 0 when none does.
absl::StatusOr<double> MaxProgrammableStrokeM(const StageModel& stage,
                                              const TorqueEnvelope& envelope,
                                              const ServoOptions& options, double cycle_hz);

// [m] The longest stroke in [two encoder counts, `hi_m`] where `reaches`
// holds, for a `reaches` that holds below any stroke where it holds: `hi_m`
// when it holds there, 0 when it holds at neither end, else a bisection to
// `rel_tol` of the stroke in at most `max_steps` steps. The search of
// MaxProgrammableStrokeM, and of the server's reachable max stroke.
double LongestStrokeReaching(const StageModel& stage, double hi_m,
                             const std::function<bool(double)>& reaches, double rel_tol,
                             int max_steps);

// [Hz] The highest rate at which the fixed-rate profile of `request` keeps
// its stroke (the full planner's real-torque branch), to 1e-4 relative,
// below request.cycle_hz; 0 when it keeps it at no rate down to 1e-3 of it.
double ProfileMaxRateHz(const StageModel& stage, FixedRateRequest request);

// [counts] The most `settings` lag their command as the axis runs them on
// `envelope` (0 when it follows them), with their prediction.
double LagCounts(const StageModel& stage, const TorqueEnvelope& envelope,
                 const VendorSettings& settings, const VendorPrediction& prediction);

// The prediction of `settings` on `envelope`.
VendorPrediction PredictOnEnvelope(const StageModel& stage, const TorqueEnvelope& envelope,
                                   const VendorSettings& settings);

// The fastest settings between `followable` (no lag) and `fastest` (past
// the limit) whose lag stays within `limit_counts`: their velocity and
// acceleration limits interpolated, by a share lambda in [0, 1] found to
// 1e-6, rounded as the drive takes them. `fastest`'s other fields are kept.
VendorSettings TrackingLimitedSettings(const StageModel& stage, const TorqueEnvelope& envelope,
                                       const VendorSettings& followable,
                                       const VendorSettings& fastest, double limit_counts);

}  // namespace shuttle::planner
