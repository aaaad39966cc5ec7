// The plan's reports on the wire.
#include "shuttle/server/plan/plan_reports.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "shuttle/server/wire/conversion.h"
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

// Nodes of the sampled cycle the thermal and energy checks of a max-rate plan read.
constexpr int kReportNodes = 400;

void Warn(v1::PlanResponse& out, const char* report, const absl::Status& status) {
  out.add_warnings(absl::StrCat(report, " not reported: ", status.message()));
}

void FillTimeOptimal(const planner::TimeOptimalPlan& p, v1::TimeOptimal* out) {
  out->set_cycle_hz(p.cycle_hz);
  out->set_symmetric_cycle_hz(p.symmetric_cycle_hz);
  out->set_paper_method_cycle_hz(p.paper_method_cycle_hz);
  out->set_gain_over_symmetric(p.gain_over_symmetric);
  out->set_gain_over_paper(p.gain_over_paper);
  out->set_stroke_m(p.stroke_m);
  out->set_move_time_s(p.move_time_s);
  out->set_accelerate_time_s(p.accelerate_time_s);
  out->set_cruise_time_s(p.cruise_time_s);
  out->set_brake_time_s(p.brake_time_s);
  out->set_peak_speed_rpm(p.peak_speed_rpm);
  out->set_switch_position_m(p.switch_position_m);
  out->set_reaches_speed_cap(p.reaches_speed_cap);
  out->set_leans_on_torque_floor(p.leans_on_torque_floor);
  FillBinding(p.binding, out->mutable_binding());
}

void FillFeasible(const planner::FeasibleSettings& f, v1::FeasibleSettings* out) {
  *out->mutable_vendor_settings() = ToWire(f.settings);
  out->set_cycle_hz(f.cycle_hz);
  out->set_predicted_cycle_hz(f.prediction.predicted_cycle_hz);
  out->set_time_optimal_cycle_hz(f.time_optimal_cycle_hz);
  out->set_shortfall(f.shortfall);
  out->set_move_time_s(f.move_time_s);
  out->set_peak_speed_rpm(f.peak_speed_rpm);
  out->set_cruises(f.cruises);
  FillBinding(f.binding, out->mutable_binding());
}

void FillFollowability(const planner::Followability& f, v1::Followability* out) {
  out->set_followable(f.followable);
  out->set_acceleration_margin_rpm_s(f.acceleration_margin_rpm_s);
  out->set_first_failing_speed_rpm(f.first_failing_speed_rpm);
  out->set_failing_until_rpm(f.failing_until_rpm);
  out->set_braking_fails(f.braking_fails);
  out->set_first_braking_failure_rpm(f.first_braking_failure_rpm);
  FillBinding(f.binding, out->mutable_binding());
}

void FillThermal(const planner::ThermalCheck& t, v1::Thermal* out) {
  out->set_rms_torque_n_m(t.rms_torque_n_m);
  out->set_peak_torque_n_m(t.peak_torque_n_m);
  out->set_rms_speed_rpm(t.rms_speed_rpm);
  out->set_rated_torque_n_m(t.rated_torque_n_m);
  // (T_rms / 0)^2 where the rated curve has ended: 0 on the wire, with
  // continuous false and no time allowed, rather than an infinity.
  out->set_thermal_load(std::isfinite(t.thermal_load) ? t.thermal_load : 0.0);
  out->set_continuous(t.continuous);
  // +inf (continuous) is not a number a client should have to handle: 0.
  out->set_time_allowed_s(std::isfinite(t.time_allowed_s) ? t.time_allowed_s : 0.0);
  out->set_time_constant_s(t.time_constant_s);
  FillBinding(t.binding, out->mutable_binding());
}

void FillEnergy(const planner::CycleEnergy& e, v1::Energy* out) {
  out->set_motoring_work_j(e.motoring_work_j);
  out->set_regenerated_work_j(e.regenerated_work_j);
  out->set_friction_work_j(e.friction_work_j);
  out->set_copper_loss_j(e.copper_loss_j);
  out->set_electrical_input_j(e.electrical_input_j);
  out->set_electrical_returned_j(e.electrical_returned_j);
  out->set_net_electrical_j(e.net_electrical_j);
  out->set_regenerated_share(e.regenerated_share);
  out->set_mean_electrical_power_w(e.mean_electrical_power_w);
  out->set_peak_mechanical_power_w(e.peak_mechanical_power_w);
}

// Thermal and energy of one sampled cycle.
void AddCycleChecks(const planner::StageModel& stage, const ReportOptions& reports,
                    const planner::SampledTrajectory& cycle, v1::PlanResponse& out) {
  absl::StatusOr<planner::ThermalCheck> thermal =
      planner::CheckThermal(stage.motor, cycle, reports.thermal);
  if (thermal.ok()) {
    FillThermal(*thermal, out.mutable_thermal());
    out.mutable_thermal()->set_time_constant_source(reports.thermal_source);
    if (!thermal->continuous) {
      out.add_warnings(absl::StrCat("thermal: RMS torque ", thermal->rms_torque_n_m,
                                    " N m is above the rated ", thermal->rated_torque_n_m,
                                    " N m; the cycle can be held about ", thermal->time_allowed_s,
                                    " s from cold"));
    }
  } else {
    Warn(out, "thermal", thermal.status());
  }
  absl::StatusOr<planner::CycleEnergy> energy = planner::ComputeCycleEnergy(cycle, reports.energy);
  if (energy.ok()) {
    FillEnergy(*energy, out.mutable_energy());
    out.mutable_energy()->set_motor_constant_source(reports.energy_source);
  } else {
    Warn(out, "energy", energy.status());
  }
}

// The time-optimal and feasible-settings reports for a stroke, with the
// per-move overheads `dwell_ms` and `move_done_delay_ms` [ms].
void AddStrokeReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                      const planner::KnownMaxRates& known, const planner::ServoOptions& options,
                      double stroke_m, double dwell_ms, double move_done_delay_ms,
                      const planner::DriveTimingSettings& timing, v1::PlanResponse& out) {
  planner::TimeOptimalRequest t;
  t.stroke_m = stroke_m;
  // Both per-move overheads, as the feasible settings' time-optimal rate counts them.
  t.dwell_ms = dwell_ms + move_done_delay_ms;
  t.envelope = options.planner.envelope;
  absl::StatusOr<planner::TimeOptimalPlan> optimal =
      planner::PlanTimeOptimal(stage, envelope, t, known);
  if (optimal.ok()) {
    FillTimeOptimal(*optimal, out.mutable_time_optimal());
  } else {
    Warn(out, "time_optimal", optimal.status());
  }
  planner::FeasibleSettingsRequest f;
  f.stroke_m = stroke_m;
  f.dwell_ms = dwell_ms;
  f.move_done_delay_ms = move_done_delay_ms;
  f.timing = timing;
  f.envelope = options.planner.envelope;
  absl::StatusOr<planner::FeasibleSettings> feasible =
      planner::PlanFeasibleSettings(stage, envelope, f);
  if (feasible.ok()) {
    FillFeasible(*feasible, out.mutable_feasible_settings());
  } else {
    Warn(out, "feasible_settings", feasible.status());
  }
}

void AddFollowability(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                      const planner::VendorSettings& settings, v1::PlanResponse& out) {
  if (absl::Status valid = settings.Validate(stage.motor); !valid.ok()) {
    Warn(out, "followability", valid);
    return;
  }
  FillFollowability(planner::CheckFollowable(envelope, settings), out.mutable_followability());
}

}  // namespace

absl::StatusOr<ReportOptions> ToReportOptions(const v1::PlanOptions& wire,
                                              const planner::MotorModel* motor) {
  ReportOptions r;
  const std::string catalogue =
      motor != nullptr ? absl::StrCat("motor catalogue (", motor->name, ")") : "";
  if (wire.has_thermal_time_constant_s()) {
    r.thermal.time_constant_s = wire.thermal_time_constant_s();
    r.thermal_source = "request";
  } else if (motor != nullptr && motor->thermal_time_constant_s) {
    r.thermal.time_constant_s = *motor->thermal_time_constant_s;
    r.thermal_source = catalogue;
  } else {
    r.thermal_source = absl::StrCat("placeholder (", r.thermal.time_constant_s,
                                    " s): set the motor's thermal_time_constant_s");
    r.thermal_placeholder = true;
  }
  if (wire.has_motor_constant_n_m_per_sqrt_w()) {
    r.energy.motor_constant_n_m_per_sqrt_w = wire.motor_constant_n_m_per_sqrt_w();
    r.energy_source = "request";
  } else if (motor != nullptr && motor->motor_constant_n_m_per_sqrt_w) {
    r.energy.motor_constant_n_m_per_sqrt_w = *motor->motor_constant_n_m_per_sqrt_w;
    r.energy_source = catalogue;
  } else {
    r.energy_source = absl::StrCat("placeholder (", r.energy.motor_constant_n_m_per_sqrt_w,
                                   " N m/sqrt(W)): set the motor's motor_constant_n_m_per_sqrt_w");
  }
  if (wire.has_regen_efficiency()) r.energy.regen_efficiency = wire.regen_efficiency();
  if (wire.has_tracking_limit_counts()) {
    r.tracking_limit_counts = wire.tracking_limit_counts();
    if (!(r.tracking_limit_counts > 0.0 && r.tracking_limit_counts <= 1e9)) {
      return base::InvalidField("options.tracking_limit_counts", r.tracking_limit_counts,
                                "must be in (0, 1e9]");
    }
  }
  // PlanOptions holds both models' fields flat, the thermal one prefixed.
  SHUTTLE_RETURN_IF_ERROR(
      FromRequest(r.thermal.Validate(), {{"time_constant_s", "options.thermal_time_constant_s"}}));
  SHUTTLE_RETURN_IF_ERROR(FromRequest(r.energy.Validate(), {{"", "options"}}));
  return r;
}

void AddServoReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                     const planner::KnownMaxRates& known, const planner::ServoOptions& options,
                     const ReportOptions& reports, double stroke_m, double cycle_hz,
                     const planner::VendorSettings& settings, v1::PlanResponse& out,
                     const planner::SampledTrajectory* result_cycle) {
  AddStrokeReports(stage, envelope, known, options, stroke_m, options.dwell_ms,
                   options.move_done_delay_ms, options.timing, out);
  AddFollowability(stage, envelope, settings, out);
  if (result_cycle != nullptr) {
    AddCycleChecks(stage, reports, *result_cycle, out);
    return;
  }
  planner::PlannerOptions sampling = options.planner;
  sampling.nodes = kReportNodes;
  planner::SampledTrajectory cycle;
  planner::SampleMaxTrajectory(envelope, stage.MetresPerRadian(), cycle_hz, sampling, cycle);
  AddCycleChecks(stage, reports, cycle, out);
}

void AddPredictReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                       const planner::ServoOptions& options,
                       const planner::VendorSettings& settings, v1::PlanResponse& out) {
  // The settings' own overheads, not the options' defaults.
  AddStrokeReports(stage, envelope, {}, options,
                   planner::CountsToStroke(stage, settings.distance_counts), settings.dwell_ms,
                   settings.move_done_delay_ms, settings.timing, out);
  AddFollowability(stage, envelope, settings, out);
}

void AddFixedRateReports(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                         const planner::FixedRateRequest& request, const ReportOptions& reports,
                         const planner::SampledTrajectory& real, bool include_trajectory,
                         v1::PlanResponse& out) {
  planner::PeriodicPlanRequest p;
  p.profile = request.profile;
  p.cycle_hz = request.cycle_hz;
  p.nodes = request.options.nodes;
  p.envelope = request.options.envelope;
  absl::StatusOr<planner::PeriodicPlan> periodic = planner::PlanPeriodic(stage, envelope, p);
  if (periodic.ok()) {
    v1::PeriodicPlan* w = out.mutable_periodic();
    w->set_stroke_m(periodic->stroke_m);
    w->set_cycle_hz(periodic->cycle_hz);
    w->set_speed_cap_stroke_m(periodic->speed_cap_stroke_m);
    w->set_peak_rpm(periodic->peak_rpm);
    w->set_peak_motor_torque_n_m(periodic->peak_motor_torque_n_m);
    w->set_rms_motor_torque_n_m(periodic->rms_motor_torque_n_m);
    w->set_torque_utilisation(periodic->torque_utilisation);
    w->set_binding_phase(periodic->binding_phase);
    w->set_leans_on_torque_floor(periodic->leans_on_torque_floor);
    FillBinding(periodic->binding, w->mutable_binding());
    if (include_trajectory) FillTrajectory(periodic->trajectory, w->mutable_trajectory());
  } else {
    Warn(out, "periodic", periodic.status());
  }
  AddCycleChecks(stage, reports, real, out);
}

void FillSweepColumns(const v1::PlanResponse& plan, v1::SweepPoint& point) {
  if (plan.has_time_optimal()) {
    point.set_time_optimal_cycle_hz(plan.time_optimal().cycle_hz());
    point.set_symmetric_cycle_hz(plan.time_optimal().symmetric_cycle_hz());
    point.set_paper_method_cycle_hz(plan.time_optimal().paper_method_cycle_hz());
  }
  if (plan.has_feasible_settings()) {
    point.set_feasible_cycle_hz(plan.feasible_settings().cycle_hz());
    *point.mutable_feasible_settings() = plan.feasible_settings().vendor_settings();
  }
  if (plan.has_periodic()) point.set_periodic_stroke_m(plan.periodic().stroke_m());
  if (plan.has_thermal()) {
    point.set_rms_torque_n_m(plan.thermal().rms_torque_n_m());
    point.set_rated_torque_n_m(plan.thermal().rated_torque_n_m());
    point.set_thermal_continuous(plan.thermal().continuous());
    point.set_thermal_time_allowed_s(plan.thermal().time_allowed_s());
  }
  if (plan.has_energy()) {
    point.set_energy_per_cycle_j(plan.energy().net_electrical_j());
    point.set_regenerated_share(plan.energy().regenerated_share());
  }
}

}  // namespace shuttle::server
