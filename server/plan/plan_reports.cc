// The plan's reports, made beside its result.
#include "shuttle/server/plan/plan_reports.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/periodic_plan.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::server {
namespace {

// Samples of the programmed cycle the thermal and energy checks read.
constexpr int kProgrammedCycleSamples = 400;

void Warn(PlanResult& out, const char* report, const absl::Status& status) {
  out.warnings.push_back(absl::StrCat(report, " not reported: ", status.message()));
}

// Thermal and energy of one sampled cycle.
void AddCycleChecks(const planner::StageModel& stage, const ReportOptions& reports,
                    const planner::SampledTrajectory& cycle, PlanResult& out) {
  absl::StatusOr<planner::ThermalCheck> thermal =
      planner::CheckThermal(stage.motor, cycle, reports.thermal);
  if (thermal.ok()) {
    out.reports.thermal = *thermal;
    out.reports.thermal_source = reports.thermal_source;
    if (!thermal->continuous) {
      out.warnings.push_back(absl::StrFormat(
          "thermal: the settings' RMS torque of %.3g N m is above the rated %.3g N m; their "
          "cycle can be held about %.0f s from cold",
          thermal->rms_torque_n_m, thermal->rated_torque_n_m, thermal->time_allowed_s));
    }
  } else {
    Warn(out, "thermal", thermal.status());
  }
  absl::StatusOr<planner::CycleEnergy> energy = planner::ComputeCycleEnergy(cycle, reports.energy);
  if (energy.ok()) {
    out.reports.energy = *energy;
    out.reports.energy_source = reports.energy_source;
  } else {
    Warn(out, "energy", energy.status());
  }
}

// The time-optimal and feasible-settings reports for a stroke, with the
// per-move overheads `dwell_ms` and `move_done_delay_ms` [ms].
void AddStrokeReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                      const planner::KnownMaxRates& known, const planner::ServoOptions& options,
                      double stroke_m, double dwell_ms, double move_done_delay_ms,
                      const planner::DriveTimingSettings& timing, PlanResult& out) {
  planner::TimeOptimalRequest t;
  t.stroke_m = stroke_m;
  // Both per-move overheads, as the feasible settings' time-optimal rate counts them.
  t.dwell_ms = dwell_ms + move_done_delay_ms;
  t.envelope = options.planner.envelope;
  absl::StatusOr<planner::TimeOptimalPlan> optimal =
      planner::PlanTimeOptimal(stage, envelope, t, known);
  if (optimal.ok()) {
    out.reports.time_optimal = *optimal;
  } else {
    Warn(out, "time_optimal", optimal.status());
  }
  planner::FeasibleSettingsRequest f;
  f.stroke_m = stroke_m;
  f.options = options;  // its envelope; the move's own overheads and timing:
  f.options.dwell_ms = dwell_ms;
  f.options.move_done_delay_ms = move_done_delay_ms;
  f.options.timing = timing;
  absl::StatusOr<planner::FeasibleSettings> feasible =
      planner::PlanFeasibleSettings(stage, envelope, f);
  if (feasible.ok()) {
    out.reports.feasible = *feasible;
  } else {
    Warn(out, "feasible_settings", feasible.status());
  }
}

void AddFollowability(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                      const planner::VendorSettings& settings, PlanResult& out) {
  if (absl::Status valid = settings.Validate(stage.motor); !valid.ok()) {
    Warn(out, "followability", valid);
    return;
  }
  out.reports.followability = planner::CheckFollowable(envelope, settings);
}

}  // namespace

planner::SampledTrajectory ProgrammedCycle(const planner::StageModel& stage,
                                           const planner::TorqueEnvelope& envelope,
                                           const planner::VendorSettings& settings,
                                           const planner::VendorPrediction& prediction) {
  const double angle_rad =
      planner::CountsToStroke(stage, settings.distance_counts) / stage.MetresPerRadian();
  return planner::SampleVendorCycle(envelope, stage.MetresPerRadian(), angle_rad, settings,
                                    prediction, kProgrammedCycleSamples);
}

void AddProgrammedCycleChecks(const planner::StageModel& stage,
                              const planner::TorqueEnvelope& envelope,
                              const ReportOptions& reports,
                              const planner::VendorSettings& settings,
                              const planner::VendorPrediction& prediction, PlanResult& out) {
  AddCycleChecks(stage, reports, ProgrammedCycle(stage, envelope, settings, prediction), out);
}

void AddServoReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                     const planner::KnownMaxRates& known, const planner::ServoOptions& options,
                     double stroke_m, const planner::VendorSettings& settings, PlanResult& out) {
  AddStrokeReports(stage, envelope, known, options, stroke_m, options.dwell_ms,
                   options.move_done_delay_ms, options.timing, out);
  AddFollowability(stage, envelope, settings, out);
}

void AddPredictReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                       const planner::ServoOptions& options,
                       const planner::VendorSettings& settings, PlanResult& out) {
  // The settings' own overheads, not the options' defaults.
  AddStrokeReports(stage, envelope, {}, options,
                   planner::CountsToStroke(stage, settings.distance_counts), settings.dwell_ms,
                   settings.move_done_delay_ms, settings.timing, out);
  AddFollowability(stage, envelope, settings, out);
}

void AddFixedRateReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                         const planner::FixedRateRequest& request, bool include_trajectory,
                         PlanResult& out) {
  planner::PeriodicPlanRequest p;
  p.profile = request.profile;
  p.cycle_hz = request.cycle_hz;
  p.nodes = request.options.nodes;
  p.envelope = request.options.envelope;
  absl::StatusOr<planner::PeriodicPlan> periodic = planner::PlanPeriodic(stage, envelope, p);
  if (periodic.ok()) {
    out.reports.periodic = *std::move(periodic);
    out.reports.periodic_trajectory = include_trajectory;
  } else {
    Warn(out, "periodic", periodic.status());
  }
}

}  // namespace shuttle::server
