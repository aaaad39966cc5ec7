// Calibrate: fit the per-move overhead (what the drive adds to every move,
// planner/drive_timing.h) to one measured cycle rate, re-predict the other
// strokes of the same settings, and save it for an axis; and the saved
// calibrations an axis's later predictions use.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/server/plan/calibrate_types.h"
#include "shuttle/server/service_context.h"

namespace shuttle::server {

// Saved calibrations kept per axis: a save past it removes the oldest.
inline constexpr int kMaxSavedCalibrations = 100;

// The fit, the bounds and the re-predictions. INVALID_ARGUMENT /
// OUT_OF_RANGE name the request field: a measured rate above the
// time-optimal bound, or above what the settings give with no drive
// overhead at all, is OUT_OF_RANGE measured_cycle_hz with the bound.
// Saving needs `axis`; the caller checks the operate role for it.
absl::StatusOr<CalibrateResult> RunCalibrate(ServiceContext& context, const CalibrateCall& call);

// The saved calibrations of `axis` (empty: every axis), newest first.
absl::StatusOr<std::vector<CalibrationRecord>> RunListCalibrations(ServiceContext& context,
                                                                   const std::string& axis);

// Reads every axis's latest saved calibration into the context, once, at
// start-up (a store error counts as none, and is logged).
void LoadLatestCalibrations(ServiceContext& context);

// The latest saved calibration of `axis`, if any: from memory, never the
// disk (a Stop must never wait behind a call that waits for the disk).
std::optional<CalibrationRecord> LatestCalibration(ServiceContext& context,
                                                   const std::string& axis);
// [ms] Its overhead correction, which every prediction of a motion on the
// axis adds; unset: no calibration.
std::optional<double> CalibrationCorrectionMs(ServiceContext& context, const std::string& axis);

}  // namespace shuttle::server
