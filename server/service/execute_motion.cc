// An ExecuteRequest's motion: convert, then the execution policy.
#include "shuttle/server/service/execute_motion.h"

#include "google/protobuf/util/json_util.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/server/plan/plan.h"
#include "shuttle/server/wire/conversion.h"
#include "shuttle/server/wire/plan_wire.h"

namespace shuttle::server {

absl::StatusOr<MotionSpec> MotionOf(ServiceContext& context, const v1::ExecuteRequest& request) {
  switch (request.motion_case()) {
    case v1::ExecuteRequest::kVendorSettings:
      return GivenMotion(FromWire(request.vendor_settings()));
    case v1::ExecuteRequest::kPlan: {
      const v1::PlanRequest& plan = request.plan();
      if (plan.goal_case() == v1::PlanRequest::GOAL_NOT_SET) {
        return base::InvalidField("plan.goal",
                                  "not set; give fixed_rate, max_rate, stroke_for_rate or predict");
      }
      SHUTTLE_ASSIGN_OR_RETURN(const AxisEntry* axis, context.axes.Find(request.axis()));
      // Over the axis's own stage (its configured load included).
      absl::StatusOr<planner::StageModel> stage =
          ResolveStageOver(plan.stage(), context.catalog, axis->stage);
      absl::StatusOr<PlanOptions> options =
          stage.ok() ? PlanOptionsFromWire(plan.options(), stage->motor)
                     : absl::StatusOr<PlanOptions>(stage.status());
      absl::StatusOr<MotionSpec> motion =
          options.ok() ? PlannedMotion(*axis, *stage, PreparePlan(*stage, *options),
                                       FromWire(plan, PlanDetail::kAnswer))
                       : absl::StatusOr<MotionSpec>(options.status());
      if (!motion.ok()) return FromRequest(motion.status(), {{"", "plan"}});
      return motion;
    }
    case v1::ExecuteRequest::MOTION_NOT_SET:
      break;
  }
  return base::InvalidField("motion", "not set; give vendor_settings or plan");
}

absl::StatusOr<MotionSpec> MotionOfRecordedRequest(ServiceContext& context,
                                                   const std::string& request_json) {
  v1::ExecuteRequest executed;
  google::protobuf::util::JsonParseOptions parse;
  parse.ignore_unknown_fields = true;
  if (!google::protobuf::util::JsonStringToMessage(request_json, &executed, parse).ok()) {
    return absl::DataLossError("the run's request is unreadable");
  }
  return MotionOf(context, executed);
}

}  // namespace shuttle::server
