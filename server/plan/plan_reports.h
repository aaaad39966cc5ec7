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

// The cycle the axis runs with `settings` (predicted as `prediction`): what
// every thermal and energy figure of a Plan reads, the recommendation's and
// the reports' alike, so each quantity has one value (issue 25).
planner::SampledTrajectory ProgrammedCycle(const planner::StageModel& stage,
                                           const planner::TorqueEnvelope& envelope,
                                           const planner::VendorSettings& settings,
                                           const planner::VendorPrediction& prediction);

// Adds the thermal and energy checks of the cycle the settings to program
// (`settings`, `prediction`) run.
void AddProgrammedCycleChecks(const planner::StageModel& stage,
                              const planner::TorqueEnvelope& envelope,
                              const ReportOptions& reports,
                              const planner::VendorSettings& settings,
                              const planner::VendorPrediction& prediction, PlanResult& out);

// Adds the reports beside a max-rate or stroke-for-rate plan of `stroke_m`
// [m] with `settings`, on the plan's own `envelope` (built for `stage` with
// options.planner); `known` holds the max rates of the stroke the plan
// already solved.
void AddServoReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                     const planner::KnownMaxRates& known, const planner::ServoOptions& options,
                     double stroke_m, const planner::VendorSettings& settings, PlanResult& out);

// Adds the reports beside a prediction of given `settings`: the time-optimal
// and feasible-settings rates for their stroke, and whether the motor can
// follow them.
void AddPredictReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                       const planner::ServoOptions& options,
                       const planner::VendorSettings& settings, PlanResult& out);

// Adds the periodic alternative beside a fixed-rate plan.
void AddFixedRateReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                         const planner::FixedRateRequest& request, bool include_trajectory,
                         PlanResult& out);

}  // namespace shuttle::server
