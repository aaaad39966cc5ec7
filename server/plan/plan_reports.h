// The plan's reports (METHOD.md section 5, beyond the paper), into a
// PlanResult: the time-optimal stroke, the fastest followable vendor
// settings, whether given settings can be followed, the exactly periodic
// fixed-rate plan, and the thermal and energy checks of a cycle.
//
// A report that cannot be made for a result (say, a motor without a rated
// curve has no thermal check) leaves its message unset and adds a warning;
// it never fails the plan it sits beside.
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/planner/energy.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/thermal.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/vendor_cycle.h"
#include "shuttle/server/plan/plan_types.h"

namespace shuttle::server {

// Adds the reports beside a max-rate or stroke-for-rate plan of `stroke_m`
// [m] whose max trajectory runs at `cycle_hz` [Hz] with `settings`, on the
// plan's own `envelope` (built for `stage` with options.planner); `known`
// holds the max rates of the stroke the plan already solved.
// With `result_cycle` the thermal and energy checks read that cycle (a
// duty's settings as the axis runs them) instead of the max trajectory.
void AddServoReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                     const planner::KnownMaxRates& known, const planner::ServoOptions& options,
                     const ReportOptions& reports, double stroke_m, double cycle_hz,
                     const planner::VendorSettings& settings, PlanResult& out,
                     const planner::SampledTrajectory* result_cycle = nullptr);

// Adds the reports beside a prediction of given `settings`: the time-optimal
// and feasible-settings rates for their stroke, and whether the motor can
// follow them. No thermal or energy check: the planner has no sampled
// vendor cycle.
void AddPredictReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                       const planner::ServoOptions& options,
                       const planner::VendorSettings& settings, PlanResult& out);

// Adds the periodic alternative and the thermal and energy checks of the
// fixed-rate result `real` beside a fixed-rate plan.
void AddFixedRateReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                         const planner::FixedRateRequest& request, const ReportOptions& reports,
                         const planner::SampledTrajectory& real, bool include_trajectory,
                         PlanResult& out);

}  // namespace shuttle::server
