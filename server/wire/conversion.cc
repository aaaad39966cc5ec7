// proto <-> planner conversion and the Plan computation.
#include "shuttle/server/wire/conversion.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/server/service/grpc_status.h"
#include "shuttle/server/plan/plan_reports.h"
#include "shuttle/server/plan/recommendation.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/units.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {
namespace {

using planner::CurvePoint;

void CopyCurve(const google::protobuf::RepeatedPtrField<v1::CurvePoint>& wire,
               planner::TorqueSpeedCurve& curve) {
  if (wire.empty()) return;
  curve.points.clear();
  for (const v1::CurvePoint& p : wire) curve.points.push_back({p.speed_rpm(), p.torque_n_m()});
}

void CopyCurve(const planner::TorqueSpeedCurve& curve,
               google::protobuf::RepeatedPtrField<v1::CurvePoint>* wire) {
  for (const CurvePoint& p : curve.points) {
    v1::CurvePoint* out = wire->Add();
    out->set_speed_rpm(p.speed_rpm);
    out->set_torque_n_m(p.torque_n_m);
  }
}

planner::ProfileShape ToShape(v1::ProfileShape shape) {
  switch (shape) {
    case v1::PROFILE_SHAPE_TRIANGULAR: return planner::ProfileShape::kTriangular;
    case v1::PROFILE_SHAPE_QUINTIC: return planner::ProfileShape::kQuintic;
    case v1::PROFILE_SHAPE_SINUSOIDAL: return planner::ProfileShape::kSinusoidal;
    case v1::PROFILE_SHAPE_CYCLOIDAL: return planner::ProfileShape::kCycloidal;
    default: return planner::ProfileShape::kTrapezoidal;
  }
}

// The drive timing a PlanOptions or VendorSettings message gives (the two
// carry the same optional fields).
template <typename Wire>
planner::DriveTimingSettings TimingFromWire(const Wire& w) {
  planner::DriveTimingSettings t;
  if (w.has_ras_delay_ms()) t.ras_delay_ms = w.ras_delay_ms();
  if (w.has_move_done_verify_ms()) t.move_done_verify_ms = w.move_done_verify_ms();
  if (w.has_in_range_window_counts()) t.in_range_window_counts = w.in_range_window_counts();
  if (w.has_per_move_overhead_ms()) t.per_move_overhead_ms = w.per_move_overhead_ms();
  return t;
}

// Where a prediction's drive timing came from, when the request gave it.
const char* TimingSource(const planner::DriveTimingSettings& t) {
  if (t.per_move_overhead_ms) return "request (per_move_overhead_ms)";
  if (t.ras_delay_ms || t.move_done_verify_ms || t.in_range_window_counts) return "request";
  return "defaults";
}

// The max trajectory of a max-rate or stroke-for-rate plan, sampled at the
// options' nodes (what `plot trajectory` draws), unless omitted.
void FillMaxTrajectory(const planner::StageModel& stage, const planner::TorqueEnvelope& envelope,
                       const planner::ServoOptions& options, const v1::PlanRequest& request,
                       double cycle_hz, v1::PlanResponse& out) {
  if (request.omit_trajectory()) return;
  planner::SampledTrajectory cycle;
  planner::SampleMaxTrajectory(envelope, stage.MetresPerRadian(), cycle_hz, options.planner, cycle);
  FillTrajectory(cycle, out.mutable_trajectory());
}

void FillServoPlan(const planner::ServoPlan& plan, v1::PlanResponse& out) {
  out.set_branch(v1::BRANCH_MAX_TRAJECTORY);
  out.set_branch_reason(plan.reaches_speed_cap
                            ? "the max trajectory reaches the motor's speed limit"
                            : "the max trajectory accelerates on the envelope for a quarter period");
  out.set_stroke_m(plan.stroke_m);
  out.set_cycle_hz(plan.cycle_hz);
  out.set_peak_rpm(plan.peak_speed_rpm);
  out.set_predicted_cycle_hz(plan.prediction.predicted_cycle_hz);
  *out.mutable_vendor_settings() = ToWire(plan.vendor_settings);
  FillBinding(plan.binding, out.mutable_binding());
  out.set_reaches_speed_cap(plan.reaches_speed_cap);
  out.set_leans_on_torque_floor(plan.leans_on_torque_floor);
  out.set_move_time_s(plan.prediction.move_time_s);
  out.set_commanded_move_time_s(plan.prediction.commanded_move_time_s);
  FillDriveOverhead(plan.prediction, TimingSource(plan.vendor_settings.timing), out);
  if (plan.leans_on_torque_floor) {
    out.add_warnings("the result leans on the model's torque floor at speed");
  }
}

}  // namespace

void FillPrediction(const planner::VendorSettings& settings,
                    const planner::VendorPrediction& prediction, v1::PlanResponse& out) {
  *out.mutable_vendor_settings() = ToWire(settings);
  out.set_predicted_cycle_hz(prediction.predicted_cycle_hz);
  out.set_move_time_s(prediction.move_time_s);
  out.set_commanded_move_time_s(prediction.commanded_move_time_s);
  FillDriveOverhead(prediction, TimingSource(settings.timing), out);
}

void FillTrajectory(const planner::SampledTrajectory& t, v1::Trajectory* out) {
  const auto copy = [](const Eigen::ArrayXd& column, google::protobuf::RepeatedField<double>* f) {
    f->Reserve(static_cast<int>(column.size()));
    for (Eigen::Index k = 0; k < column.size(); ++k) f->Add(column[k]);
  };
  copy(t.time_s, out->mutable_time_s());
  copy(t.position_m, out->mutable_position_m());
  copy(t.velocity_m_s, out->mutable_velocity_m_s());
  copy(t.acceleration_m_s2, out->mutable_acceleration_m_s2());
  copy(t.net_torque_n_m, out->mutable_net_torque_n_m());
  copy(t.motor_torque_n_m, out->mutable_motor_torque_n_m());
  copy(t.speed_rpm, out->mutable_speed_rpm());
}

void FillBinding(const planner::BindingConstraint& b, v1::Binding* out) {
  out->set_limit(ToWire(b.limit));
  out->set_at_speed_rpm(b.at_speed_rpm);
  out->set_detail(b.detail);
}

absl::StatusOr<planner::StageModel> ResolveStage(const v1::StageModel& wire, const Catalog& catalog,
                                                 const std::string& default_stage) {
  absl::StatusOr<planner::StageModel> base =
      catalog.Stage(wire.stage_name().empty() ? default_stage : wire.stage_name());
  if (!base.ok()) return FromRequest(base.status(), {{"", "stage"}});
  return ResolveStageOver(wire, catalog, *base);
}

absl::StatusOr<planner::StageModel> ResolveStageOver(const v1::StageModel& wire,
                                                     const Catalog& catalog,
                                                     const planner::StageModel& base) {
  planner::StageModel stage = base;
  if (!wire.stage_name().empty()) {
    absl::StatusOr<planner::StageModel> named = catalog.Stage(wire.stage_name());
    if (!named.ok()) return FromRequest(named.status(), {{"", "stage"}});
    stage = *std::move(named);
  }
  const v1::Motor& m = wire.motor();
  if (!m.catalog_name().empty()) {
    absl::StatusOr<planner::MotorModel> motor = catalog.Motor(m.catalog_name());
    if (!motor.ok()) return FromRequest(motor.status(), {{"", "stage.motor"}});
    stage.motor = *std::move(motor);
  }
  if (!m.peak().empty() || !m.rated().empty()) stage.motor.name = "inline";
  CopyCurve(m.peak(), stage.motor.peak);
  CopyCurve(m.rated(), stage.motor.rated);
  if (m.has_rotor_inertia_kg_m2()) stage.motor.rotor_inertia_kg_m2 = m.rotor_inertia_kg_m2();
  if (m.has_max_speed_rpm()) stage.motor.max_speed_rpm = m.max_speed_rpm();
  if (m.has_encoder_counts_per_rev()) stage.motor.encoder_counts_per_rev = m.encoder_counts_per_rev();
  const v1::BallScrew& s = wire.screw();
  if (s.has_diameter_m()) stage.screw.diameter_m = s.diameter_m();
  if (s.has_length_m()) stage.screw.length_m = s.length_m();
  if (s.has_density_kg_m3()) stage.screw.density_kg_m3 = s.density_kg_m3();
  if (s.has_inertia_kg_m2()) stage.screw.inertia_kg_m2 = s.inertia_kg_m2();
  if (s.has_lead_m()) stage.screw.lead_m = s.lead_m();
  if (s.has_efficiency()) stage.screw.efficiency = s.efficiency();
  if (wire.has_coupling_inertia_kg_m2()) stage.coupling_inertia_kg_m2 = wire.coupling_inertia_kg_m2();
  if (wire.has_platform_mass_kg()) stage.platform_mass_kg = wire.platform_mass_kg();
  if (wire.has_load_kg()) stage.load_mass_kg = wire.load_kg();
  if (wire.has_rail_friction_coefficient()) {
    stage.rail_friction_coefficient = wire.rail_friction_coefficient();
  }
  if (wire.has_viscous_damping_n_m_s_per_rad()) {
    stage.viscous_damping_n_m_s_per_rad = wire.viscous_damping_n_m_s_per_rad();
  }
  if (wire.has_gravity_m_s2()) stage.gravity_m_s2 = wire.gravity_m_s2();
  if (wire.has_torque_floor_n_m()) stage.torque_floor_n_m = wire.torque_floor_n_m();
  if (wire.has_travel_m()) stage.travel_m = wire.travel_m();
  if (wire.has_effective_inertia_kg_m2()) {
    stage.measured_inertia_kg_m2 = wire.effective_inertia_kg_m2();
  }
  if (wire.has_coulomb_torque_n_m()) stage.measured_coulomb_n_m = wire.coulomb_torque_n_m();
  SHUTTLE_RETURN_IF_ERROR(FromRequest(stage.Validate(), {{"", "stage"}}));
  return stage;
}

absl::StatusOr<planner::ServoOptions> ToServoOptions(const v1::PlanOptions& wire) {
  planner::ServoOptions o;
  o.planner.mode = wire.mode() == v1::PLANNER_MODE_PHYSICAL ? planner::PlannerMode::kPhysical
                                                            : planner::PlannerMode::kPaper;
  o.planner.envelope.level = wire.torque_level() == v1::TORQUE_LEVEL_RATED
                                 ? planner::TorqueLevel::kRated
                                 : planner::TorqueLevel::kPeak;
  o.planner.envelope.friction = wire.has_friction() ? wire.friction() : true;
  o.planner.nodes = wire.nodes() == 0 ? 200 : wire.nodes();
  if (wire.has_dwell_ms()) o.dwell_ms = wire.dwell_ms();
  if (wire.has_move_done_delay_ms()) o.move_done_delay_ms = wire.move_done_delay_ms();
  o.timing = TimingFromWire(wire);
  // PlanOptions holds the planner's options and the drive timing flat.
  SHUTTLE_RETURN_IF_ERROR(
      FromRequest(o.Validate(), {{"", "options"}, {"planner", "options"}, {"timing", "options"}}));
  return o;
}

absl::StatusOr<PreparedPlan> PreparePlan(const planner::StageModel& stage,
                                         const v1::PlanOptions& options) {
  PreparedPlan prepared;
  SHUTTLE_ASSIGN_OR_RETURN(prepared.options, ToServoOptions(options));
  SHUTTLE_ASSIGN_OR_RETURN(prepared.reports, ToReportOptions(options, &stage.motor));
  prepared.envelope = planner::TorqueEnvelope::Create(stage, prepared.options.planner.envelope);
  return prepared;
}

absl::StatusOr<v1::PlanResponse> RunPlan(const planner::StageModel& stage,
                                         const v1::PlanRequest& request, PlanDetail detail) {
  SHUTTLE_ASSIGN_OR_RETURN(const PreparedPlan prepared, PreparePlan(stage, request.options()));
  return RunPlan(stage, prepared, request, detail);
}

absl::StatusOr<v1::PlanResponse> RunPlan(const planner::StageModel& stage,
                                         const PreparedPlan& prepared,
                                         const v1::PlanRequest& request, PlanDetail detail) {
  v1::PlanResponse out;
  SHUTTLE_RETURN_IF_ERROR(RunPlan(stage, prepared, request, detail, out));
  return out;
}

absl::Status RunPlan(const planner::StageModel& stage, const PreparedPlan& prepared,
                     const v1::PlanRequest& request, PlanDetail detail, v1::PlanResponse& out) {
  const planner::ServoOptions& options = prepared.options;
  const ReportOptions& reports = prepared.reports;
  const bool full = detail == PlanDetail::kFull || detail == PlanDetail::kReports;
  const bool recommend = detail == PlanDetail::kFull || detail == PlanDetail::kAnswer;
  out.set_mode(ToWire(options.planner.mode));
  out.set_effective_inertia_kg_m2(stage.EffectiveInertia());
  switch (request.goal_case()) {
    case v1::PlanRequest::kMaxRate: {
      const double stroke_m = request.max_rate().stroke_m();
      // The planner's order of checks: the stroke, then the envelope.
      if (absl::Status s = planner::ValidateStroke(stage, stroke_m, "stroke_m"); !s.ok()) {
        return AtGoal(s, "max_rate");
      }
      if (!prepared.envelope.ok()) return AtGoal(prepared.envelope.status(), "max_rate");
      auto plan = planner::PlanMaxRate(stage, *prepared.envelope, {stroke_m, options});
      if (!plan.ok()) return AtGoal(plan.status(), "max_rate");
      FillServoPlan(*plan, out);
      FillMaxTrajectory(stage, *prepared.envelope, options, request, plan->cycle_hz, out);
      const AnswerContext answer{stage, *prepared.envelope, options, reports};
      planner::SampledTrajectory duty_cycle;  // the duty's, as the axis runs it
      if (request.max_rate().has_duty()) {
        SHUTTLE_RETURN_IF_ERROR(
            AnswerDuty(answer, request.max_rate().duty(), *plan, out, duty_cycle));
      } else if (recommend) {
        RecommendServoPlan(answer, *plan, *out.mutable_recommendation());
      }
      if (full) {
        // The plan's own rates, so the time-optimal report does not solve
        // them again: the symmetric (physical) one always, the paper one
        // when the plan is the report's paper comparison (200 nodes).
        planner::KnownMaxRates known;
        known.symmetric_hz = plan->exact_cycle_hz;
        if (options.planner.mode == planner::PlannerMode::kPaper &&
            options.planner.nodes == planner::TimeOptimalRequest().paper_nodes) {
          known.paper_hz = plan->cycle_hz;
        }
        if (request.max_rate().has_duty()) {
          // The result is the duty's settings: their cycle is what heats.
          AddServoReports(stage, *prepared.envelope, known, options, reports, plan->stroke_m,
                          plan->cycle_hz, FromWire(out.vendor_settings()), out, &duty_cycle);
        } else {
          AddServoReports(stage, *prepared.envelope, known, options, reports, plan->stroke_m,
                          plan->cycle_hz, plan->vendor_settings, out);
        }
      }
      break;
    }
    case v1::PlanRequest::kStrokeForRate: {
      const double cycle_hz = request.stroke_for_rate().cycle_hz();
      if (absl::Status s = planner::ValidateCycleRate(cycle_hz, "cycle_hz"); !s.ok()) {
        return AtGoal(s, "stroke_for_rate");
      }
      if (!prepared.envelope.ok()) {
        return AtGoal(prepared.envelope.status(), "stroke_for_rate");
      }
      auto plan = planner::PlanStrokeForRate(stage, *prepared.envelope, {cycle_hz, options});
      if (!plan.ok()) return AtGoal(plan.status(), "stroke_for_rate");
      FillServoPlan(*plan, out);
      FillMaxTrajectory(stage, *prepared.envelope, options, request, plan->cycle_hz, out);
      if (recommend) {
        RecommendServoPlan({stage, *prepared.envelope, options, reports}, *plan,
                           *out.mutable_recommendation());
      }
      if (full) {
        AddServoReports(stage, *prepared.envelope, {}, options, reports, plan->stroke_m,
                        plan->cycle_hz, plan->vendor_settings, out);
      }
      break;
    }
    case v1::PlanRequest::kPredict: {
      planner::VendorSettings vs = FromWire(request.predict().vendor_settings());
      vs.timing = vs.timing.Or(options.timing);  // the settings' own, else the options'
      // On the Plan's envelope; without one, the path that builds it says
      // why there is none (after any error in the settings).
      auto p = prepared.envelope.ok()
                   ? planner::PredictVendorCycle(stage, *prepared.envelope, vs)
                   : planner::PredictVendorCycle(stage, options.planner.envelope, vs);
      if (!p.ok()) {
        return AtGoal(p.status(), "predict",
                      {{"vendor_settings", "predict.vendor_settings"},
                       {"vendor_settings.timing", "predict.vendor_settings"}});
      }
      out.set_branch(v1::BRANCH_VENDOR_PREDICTION);
      out.set_branch_reason(p->binding.detail);
      out.set_stroke_m(planner::CountsToStroke(stage, vs.distance_counts));
      out.set_cycle_hz(p->predicted_cycle_hz);
      out.set_predicted_cycle_hz(p->predicted_cycle_hz);
      out.set_peak_rpm(p->peak_speed_rpm);
      *out.mutable_vendor_settings() = ToWire(vs);
      FillBinding(p->binding, out.mutable_binding());
      out.set_move_time_s(p->move_time_s);
      out.set_commanded_move_time_s(p->commanded_move_time_s);
      FillDriveOverhead(*p, TimingSource(vs.timing), out);
      if (p->envelope_limits_acceleration) {
        out.add_warnings("the torque envelope cannot follow the commanded acceleration at speed: "
                         "the axis lags the command");
      }
      if (recommend && prepared.envelope.ok()) {
        FillRecommendation({stage, *prepared.envelope, options, reports}, vs, *p,
                           v1::RECOMMENDATION_KIND_PREDICT, p->binding,
                           "the settings given, as the motor runs them",
                           *out.mutable_recommendation());
      }
      if (full && prepared.envelope.ok()) {
        AddPredictReports(stage, *prepared.envelope, options, vs, out);
      }
      break;
    }
    case v1::PlanRequest::kFixedRate: {
      const v1::FixedRateGoal& g = request.fixed_rate();
      planner::FixedRateRequest r;
      r.profile.shape = ToShape(g.profile());
      if (g.ramp_fraction() != 0.0) r.profile.ramp_fraction = g.ramp_fraction();
      r.stroke_m = g.stroke_m();
      r.cycle_hz = g.cycle_hz();
      r.options = options.planner;
      // FixedRateGoal holds the profile flat.
      static constexpr FieldOrigin kProfileFlat[] = {{"profile", "fixed_rate"}};
      // The planner's order of checks: the request, then the envelope.
      if (absl::Status s = r.Validate(stage); !s.ok()) return AtGoal(s, "fixed_rate", kProfileFlat);
      if (!prepared.envelope.ok()) return AtGoal(prepared.envelope.status(), "fixed_rate");
      auto plan = planner::PlanFixedRate(stage, *prepared.envelope, r);
      if (!plan.ok()) return AtGoal(plan.status(), "fixed_rate", kProfileFlat);
      const AnswerContext answer{stage, *prepared.envelope, options, reports};
      out.set_branch(ToWire(plan->branch));
      out.set_branch_reason(plan->branch_reason);
      out.set_stroke_m(plan->achieved_stroke_m);
      out.set_cycle_hz(g.cycle_hz());
      out.set_peak_rpm(plan->peak_rpm);
      FillBinding(plan->binding, out.mutable_binding());
      for (const std::string& w : plan->warnings) out.add_warnings(w);
      out.set_leans_on_torque_floor(plan->leans_on_torque_floor);
      out.set_desired_peak_rpm(plan->desired_peak_rpm);
      out.set_max_trajectory_peak_rpm(plan->max_trajectory_peak_rpm);
      out.set_max_trajectory_stroke_m(plan->max_trajectory_stroke_m);
      out.set_end_position_drift_m(plan->end_position_drift_m);
      out.set_end_velocity_drift_m_s(plan->end_velocity_drift_m_s);
      out.set_peak_motor_torque_n_m(plan->peak_motor_torque_n_m);
      out.set_rms_motor_torque_n_m(plan->rms_motor_torque_n_m);
      out.set_capped_nodes(plan->capped_nodes);
      if (!request.omit_trajectory()) {
        FillTrajectory(plan->real, out.mutable_trajectory());
        FillTrajectory(plan->desired, out.mutable_desired());
      }
      if (detail != PlanDetail::kPaperOnly) {
        SHUTTLE_RETURN_IF_ERROR(AnswerFixedRate(answer, g, r, *plan, out));
      }
      if (full) {
        AddFixedRateReports(stage, *prepared.envelope, r, reports, plan->real,
                            !request.omit_trajectory(), out);
      }
      break;
    }
    case v1::PlanRequest::GOAL_NOT_SET:
      return base::InvalidField(
          "goal", "not set; give one of fixed_rate, max_rate, stroke_for_rate, predict");
  }
  return absl::OkStatus();
}

v1::StageModel ToWire(const planner::StageModel& stage) {
  v1::StageModel w;
  w.set_stage_name(stage.name);
  v1::Motor* m = w.mutable_motor();
  // An inline motor has no catalogue name: its curves below describe it.
  if (stage.motor.name != "inline") m->set_catalog_name(stage.motor.name);
  CopyCurve(stage.motor.peak, m->mutable_peak());
  CopyCurve(stage.motor.rated, m->mutable_rated());
  m->set_rotor_inertia_kg_m2(stage.motor.rotor_inertia_kg_m2);
  m->set_max_speed_rpm(stage.motor.max_speed_rpm);
  m->set_encoder_counts_per_rev(stage.motor.encoder_counts_per_rev);
  m->set_notes(stage.motor.notes);
  v1::BallScrew* s = w.mutable_screw();
  s->set_diameter_m(stage.screw.diameter_m);
  s->set_length_m(stage.screw.length_m);
  s->set_density_kg_m3(stage.screw.density_kg_m3);
  s->set_inertia_kg_m2(stage.screw.Inertia());
  s->set_lead_m(stage.screw.lead_m);
  s->set_efficiency(stage.screw.efficiency);
  w.set_coupling_inertia_kg_m2(stage.coupling_inertia_kg_m2);
  w.set_platform_mass_kg(stage.platform_mass_kg);
  w.set_load_kg(stage.load_mass_kg);
  w.set_rail_friction_coefficient(stage.rail_friction_coefficient);
  w.set_viscous_damping_n_m_s_per_rad(stage.viscous_damping_n_m_s_per_rad);
  w.set_gravity_m_s2(stage.gravity_m_s2);
  w.set_torque_floor_n_m(stage.torque_floor_n_m);
  w.set_travel_m(stage.travel_m);
  if (stage.measured_inertia_kg_m2) w.set_effective_inertia_kg_m2(*stage.measured_inertia_kg_m2);
  if (stage.measured_coulomb_n_m) w.set_coulomb_torque_n_m(*stage.measured_coulomb_n_m);
  return w;
}

// The wire's alert bits are the HAL's (execute.proto AlertBit).
static_assert(static_cast<uint32_t>(hal::kAlertTrackingError) ==
              static_cast<uint32_t>(v1::ALERT_BIT_TRACKING_ERROR));
static_assert(static_cast<uint32_t>(hal::kAlertTravelLimit) ==
              static_cast<uint32_t>(v1::ALERT_BIT_TRAVEL_LIMIT));
static_assert(static_cast<uint32_t>(hal::kAlertLinkLost) ==
              static_cast<uint32_t>(v1::ALERT_BIT_LINK_LOST));
static_assert(static_cast<uint32_t>(hal::kAlertEStop) ==
              static_cast<uint32_t>(v1::ALERT_BIT_E_STOP));
static_assert(static_cast<uint32_t>(hal::kAlertTorqueSaturated) ==
              static_cast<uint32_t>(v1::ALERT_BIT_TORQUE_SATURATED));
static_assert(static_cast<uint32_t>(hal::kAlertHostWatchdog) ==
              static_cast<uint32_t>(v1::ALERT_BIT_HOST_WATCHDOG));

v1::TelemetrySample ToWire(const hal::AxisSample& s) {
  v1::TelemetrySample w;
  w.set_time_s(s.time_s);
  w.set_position_m(s.position_m);
  w.set_velocity_m_s(s.velocity_m_s);
  w.set_torque_n_m(s.torque_n_m);
  w.set_commanded_position_m(s.commanded_position_m);
  w.set_alerts(s.alerts);
  return w;
}

v1::Limit ToWire(planner::Limit limit) {
  switch (limit) {
    case planner::Limit::kNone:
      return v1::LIMIT_NONE;
    case planner::Limit::kTorqueEnvelope:
      return v1::LIMIT_TORQUE_ENVELOPE;
    case planner::Limit::kTorqueFloor:
      return v1::LIMIT_TORQUE_FLOOR;
    case planner::Limit::kSpeedCap:
      return v1::LIMIT_SPEED_CAP;
    case planner::Limit::kAccelerationLimit:
      return v1::LIMIT_ACCELERATION_LIMIT;
    case planner::Limit::kVelocityLimit:
      return v1::LIMIT_VELOCITY_LIMIT;
    case planner::Limit::kThermal:
      return v1::LIMIT_THERMAL;
    case planner::Limit::kTravel:
      return v1::LIMIT_TRAVEL;
  }
  return v1::LIMIT_UNSPECIFIED;
}

v1::Branch ToWire(planner::Branch branch) {
  switch (branch) {
    case planner::Branch::kRealTorque:
      return v1::BRANCH_REAL_TORQUE;
    case planner::Branch::kMaxToReal:
      return v1::BRANCH_MAX_TO_REAL;
  }
  return v1::BRANCH_UNSPECIFIED;
}

v1::PlannerMode ToWire(planner::PlannerMode mode) {
  switch (mode) {
    case planner::PlannerMode::kPaper:
      return v1::PLANNER_MODE_PAPER;
    case planner::PlannerMode::kPhysical:
      return v1::PLANNER_MODE_PHYSICAL;
  }
  return v1::PLANNER_MODE_UNSPECIFIED;
}

v1::AxisState ToWire(hal::AxisState state) {
  switch (state) {
    case hal::AxisState::kDisabled:
      return v1::AXIS_STATE_DISABLED;
    case hal::AxisState::kReady:
      return v1::AXIS_STATE_READY;
    case hal::AxisState::kMoving:
      return v1::AXIS_STATE_MOVING;
    case hal::AxisState::kFaulted:
      return v1::AXIS_STATE_FAULTED;
    case hal::AxisState::kEStopped:
      return v1::AXIS_STATE_ESTOPPED;
  }
  return v1::AXIS_STATE_UNSPECIFIED;
}

v1::VendorSettings ToWire(const planner::VendorSettings& s) {
  v1::VendorSettings w;
  w.set_distance_counts(s.distance_counts);
  w.set_vel_limit_rpm(s.vel_limit_rpm);
  w.set_acc_limit_rpm_s(s.acc_limit_rpm_s);
  w.set_dwell_ms(s.dwell_ms);
  w.set_move_done_delay_ms(s.move_done_delay_ms);
  if (s.timing.ras_delay_ms) w.set_ras_delay_ms(*s.timing.ras_delay_ms);
  if (s.timing.move_done_verify_ms) w.set_move_done_verify_ms(*s.timing.move_done_verify_ms);
  if (s.timing.in_range_window_counts) {
    w.set_in_range_window_counts(*s.timing.in_range_window_counts);
  }
  if (s.timing.per_move_overhead_ms) w.set_per_move_overhead_ms(*s.timing.per_move_overhead_ms);
  return w;
}

planner::VendorSettings FromWire(const v1::VendorSettings& w) {
  planner::VendorSettings s;
  s.distance_counts = w.distance_counts();
  s.vel_limit_rpm = w.vel_limit_rpm();
  s.acc_limit_rpm_s = w.acc_limit_rpm_s();
  s.dwell_ms = w.dwell_ms();
  s.move_done_delay_ms = w.move_done_delay_ms();
  s.timing = TimingFromWire(w);
  return s;
}

void FillDriveOverhead(const planner::VendorPrediction& p, const std::string& source,
                       v1::PlanResponse& out) {
  out.set_predicted_cycle_hz_low(p.predicted_cycle_hz_low);
  out.set_predicted_cycle_hz_high(p.predicted_cycle_hz_high);
  out.set_per_move_overhead_ms(p.per_move_overhead_ms);
  v1::DriveOverhead& d = *out.mutable_drive_overhead();
  d.set_per_move_overhead_ms(p.per_move_overhead_ms);
  d.set_ras_delay_ms(p.timing.ras_delay_ms);
  d.set_move_done_verify_ms(p.timing.move_done_verify_ms);
  d.set_in_range_window_counts(p.timing.in_range_window_counts);
  d.set_overhead_given(p.overhead_given);
  d.set_source(source);
}

const char* ProfileName(v1::ProfileShape shape) {
  return planner::ProfileShapeName(ToShape(shape));
}

}  // namespace shuttle::server
