// Calibrate: fit the per-move overhead (what the drive adds to every move,
// planner/drive_timing.h) to one measured cycle rate, re-predict the other
// strokes of the same settings, and save it for an axis (the axis's later
// predictions use it: motion/axis_calibration.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/server/motion/axis_calibration.h"
#include "shuttle/server/plan/calibrate_types.h"
#include "shuttle/server/records/run_store.h"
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

// A page of the saved calibrations of `axis` (empty: every axis), newest first, resuming after `after` (unset: the first).
absl::StatusOr<ListPage<CalibrationRecord>> RunListCalibrationPage(
    ServiceContext& context, const std::string& axis, int page_size,
    const std::optional<ListCursor>& after);

}  // namespace shuttle::server
