// A Calibrate on the wire and in the core: the request, checked field by
// field, into a CalibrateCall (its stage in the request's terms); the
// result and saved calibrations onto the wire, and back. Conversions only.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/server/config/catalog.h"
#include "shuttle/server/plan/calibrate_types.h"
#include "shuttle/v1/calibrate.pb.h"

namespace shuttle::server {

// Errors name the request field. `catalog` must outlive the call's stage
// function; `default_stage` names the stage a request without stage_name
// (and without an axis) runs on.
absl::StatusOr<CalibrateCall> CalibrateCallFromWire(const v1::CalibrateRequest& request,
                                                    const Catalog& catalog,
                                                    const std::string& default_stage);

void ToWire(const CalibrateResult& result, v1::CalibrateResponse& out);
v1::Calibration ToWire(const CalibrationRecord& record);
CalibrationRecord FromWire(const v1::Calibration& wire);

}  // namespace shuttle::server
