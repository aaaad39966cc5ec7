// A Plan that names an axis (PlanRequest.axis): it plans on the axis's
// stage (load included) with the axis's drive timing, tracking limit and
// latest saved calibration wherever the request's options give none, as an
// Execute on that axis predicts; and it says what it took.
#pragma once

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/hal/axis.h"
#include "shuttle/server/motion/axis_registry.h"
#include "shuttle/server/plan/plan_types.h"
#include "shuttle/server/records/calibration_record.h"
#include "shuttle/server/service_context.h"

namespace shuttle::server {

struct PlanAxis {
  const AxisEntry* entry = nullptr;
  hal::AxisDescription description;
  std::optional<CalibrationRecord> calibration;  // its latest saved one
  // What the plan took (PlanResponse.axis): the request's options win.
  bool tracking_limit_from_axis = false;
};

// The named axis and what it knows; NOT_FOUND naming the known axes.
absl::StatusOr<PlanAxis> FindPlanAxis(ServiceContext& context, const std::string& axis);

// Fills what `options` leave unset from the axis: the drive timing (with
// the calibration's correction) and the tracking limit. INVALID_ARGUMENT
// options.tracking_limit_counts if the axis's is out of the request's range.
absl::Status ApplyPlanAxis(PlanAxis& axis, PlanOptions& options);

}  // namespace shuttle::server
