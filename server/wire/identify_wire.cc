// Identify's request and result, wire <-> core.
#include "shuttle/server/wire/identify_wire.h"

#include <utility>

#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/server/wire/conversion.h"

namespace shuttle::server {
namespace {

void FillEstimate(const planner::ParameterEstimate& e, v1::ParameterEstimate* out) {
  out->set_value(e.value);
  out->set_std_error(e.std_error);
  out->set_ci95_low(e.ci95_low);
  out->set_ci95_high(e.ci95_high);
}

}  // namespace

absl::StatusOr<IdentifyCall> IdentifyCallFromWire(const v1::IdentifyRequest& request,
                                                  RecordedMotion motion_of) {
  if (request.run_id().empty()) {
    return base::InvalidField("run_id", "\"\"", "give the id of a recorded run");
  }
  IdentifyCall call;
  call.run_id = request.run_id();
  call.motion_of = std::move(motion_of);
  // The fit's options; the screw lead is a placeholder until the run's axis
  // is known. Bad options are refused before any record is read.
  planner::IdentificationOptions& o = call.options;
  o.velocity_unit = planner::VelocityUnit::kMetresPerS;  // telemetry carries platform speed
  o.lead_m = 1.0;
  if (request.half_window() != 0) o.half_window = request.half_window();
  if (request.has_min_speed_fraction()) o.min_speed_fraction = request.min_speed_fraction();
  if (request.has_min_speed_rad_s()) o.min_speed_rad_s = request.min_speed_rad_s();
  if (request.has_outlier_sigma()) o.outlier_sigma = request.outlier_sigma();
  SHUTTLE_RETURN_IF_ERROR(o.Validate());
  return call;
}

void ToWire(const IdentifyResult& r, v1::IdentifyResponse& out) {
  out.set_run_id(r.run_id);
  out.set_axis(r.axis);
  FillEstimate(r.inertia, out.mutable_effective_inertia_kg_m2());
  FillEstimate(r.viscous, out.mutable_viscous_damping_n_m_s_per_rad());
  FillEstimate(r.coulomb, out.mutable_coulomb_torque_n_m());
  out.set_residual_rms_n_m(r.residual_rms_n_m);
  out.set_r_squared(r.r_squared);
  out.set_samples_used(r.samples_used);
  out.set_samples_below_speed(r.samples_below_speed);
  out.set_samples_trimmed(r.samples_trimmed);
  out.set_speed_threshold_rad_s(r.speed_threshold_rad_s);
  out.set_condition_number(r.condition_number);
  out.set_model_effective_inertia_kg_m2(r.model_effective_inertia_kg_m2);
  out.set_model_viscous_damping_n_m_s_per_rad(r.model_viscous_damping_n_m_s_per_rad);
  out.set_model_coulomb_torque_n_m(r.model_coulomb_torque_n_m);
  *out.mutable_identified_stage() = ToWire(r.identified_stage);
  out.set_measured_cycle_hz(r.measured_cycle_hz);
  out.set_model_predicted_cycle_hz(r.model_predicted_cycle_hz);
  out.set_model_rate_error(r.model_rate_error);
  out.set_modelled_per_move_overhead_ms(r.modelled_per_move_overhead_ms);
  if (r.identified_per_move_overhead_ms.has_value()) {
    out.set_identified_per_move_overhead_ms(*r.identified_per_move_overhead_ms);
  }
  out.set_identified_predicted_cycle_hz(r.identified_predicted_cycle_hz);
  out.set_identified_rate_error(r.identified_rate_error);
  for (const std::string& w : r.warnings) out.add_warnings(w);
}

}  // namespace shuttle::server
