// The plan's reports (METHOD.md section 5, beyond the paper) on the wire: the
// time-optimal stroke, the fastest followable vendor settings, whether given
// settings can be followed, the exactly periodic fixed-rate plan, and the
// thermal and energy checks of a cycle. Part of the conversion layer: it
// calls the planner and fills shuttle.v1 messages, nothing else.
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
#include "shuttle/v1/plan.pb.h"
#include "shuttle/v1/sweep.pb.h"

namespace shuttle::server {

// The models of the thermal and energy reports, from PlanOptions.
struct ReportOptions {
  planner::ThermalOptions thermal;
  planner::EnergyOptions energy;
  // [counts] The axis's following-error limit the recommendation keeps its
  // lag within (recommendation.h), > 0.
  double tracking_limit_counts = planner::kDefaultTrackingLimitCounts;
  // Where the thermal time constant and the motor constant came from:
  // "request", "motor catalogue (<motor>)", or a placeholder said as such.
  std::string thermal_source;
  std::string energy_source;
  bool thermal_placeholder = false;  // the time constant is the planner's placeholder
};

// Reads and validates the report options; errors name "options.<field>".
// Values the request leaves unset come from `motor`'s facts when it has
// them, else the planner's placeholders.
absl::StatusOr<ReportOptions> ToReportOptions(const v1::PlanOptions& wire,
                                              const planner::MotorModel* motor = nullptr);

// Adds the reports beside a max-rate or stroke-for-rate plan of `stroke_m`
// [m] whose max trajectory runs at `cycle_hz` [Hz] with `settings`, on the
// plan's own `envelope` (built for `stage` with options.planner); `known`
// holds the max rates of the stroke the plan already solved.
// With `result_cycle` the thermal and energy checks read that cycle (a
// duty's settings as the axis runs them) instead of the max trajectory.
void AddServoReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                     const planner::KnownMaxRates& known, const planner::ServoOptions& options,
                     const ReportOptions& reports, double stroke_m, double cycle_hz,
                     const planner::VendorSettings& settings, v1::PlanResponse& out,
                     const planner::SampledTrajectory* result_cycle = nullptr);

// Adds the reports beside a prediction of given `settings`: the time-optimal
// and feasible-settings rates for their stroke, and whether the motor can
// follow them. No thermal or energy check: the planner has no sampled
// vendor cycle.
void AddPredictReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                       const planner::ServoOptions& options,
                       const planner::VendorSettings& settings, v1::PlanResponse& out);

// Adds the periodic alternative and the thermal and energy checks of the
// fixed-rate result `real` beside a fixed-rate plan.
void AddFixedRateReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                         const planner::FixedRateRequest& request, const ReportOptions& reports,
                         const planner::SampledTrajectory& real, bool include_trajectory,
                         v1::PlanResponse& out);

// Copies a plan's reports into the sweep point's columns.
void FillSweepColumns(const v1::PlanResponse& plan, v1::SweepPoint& point);

}  // namespace shuttle::server
