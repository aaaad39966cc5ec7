// The saved calibration each axis's predictions use, kept in memory (the
// context's latest_calibrations) so that no motion, Stop or DescribeStage
// reads the disk for it. Calibrate (plan/calibrate.h) saves and updates it.
#pragma once

#include <optional>
#include <string>

#include "shuttle/server/records/calibration_record.h"
#include "shuttle/server/service_context.h"

namespace shuttle::server {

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
