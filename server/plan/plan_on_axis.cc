#include "shuttle/server/plan/plan_on_axis.h"

#include "shuttle/base/status_macros.h"
#include "shuttle/server/motion/axis_calibration.h"
#include "shuttle/server/motion/execution.h"
#include "shuttle/server/plan/execution_policy.h"

namespace shuttle::server {

absl::StatusOr<PlanAxis> FindPlanAxis(ServiceContext& context, const std::string& axis) {
  SHUTTLE_ASSIGN_OR_RETURN(AxisEntry * entry, context.axes.Find(axis));
  PlanAxis found;
  found.entry = entry;
  found.description = entry->axis->Describe();
  found.calibration = LatestCalibration(context, entry->name);
  return found;
}

absl::Status ApplyPlanAxis(PlanAxis& axis, PlanOptions& options) {
  options.servo.timing = options.servo.timing.Or(AxisTiming(
      axis.description, axis.calibration.has_value()
                            ? std::optional<double>(axis.calibration->overhead_correction_ms)
                            : std::nullopt));
  axis.tracking_limit_from_axis = !options.reports.tracking_limit_from_request;
  return KeepClearOfAxisLimit(*axis.entry, options.reports);
}

}  // namespace shuttle::server
