// Identification of a recorded run, and the two predictions.
#include "shuttle/server/plan/identify.h"

#include <algorithm>
#include <string>

#include "absl/strings/str_cat.h"
#include "shuttle/server/wire/conversion.h"
#include "shuttle/server/service/execute_motion.h"
#include "google/protobuf/util/json_util.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/identification.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::server {
namespace {

// Telemetry Identify loads at most: 24 bytes a sample as read (48 MB at the
// bound), and the fit's working arrays beside it (measured in the README's
// "Limits").
constexpr int64_t kMaxIdentifySamples = 2'000'000;
// Samples times window length the smoothing may cost at most: it runs on a
// request thread (cancelled between chunks; measured in "Limits").
constexpr int64_t kMaxSmoothingWork = 200'000'000;

void FillEstimate(const planner::ParameterEstimate& e, v1::ParameterEstimate* out) {
  out->set_value(e.value);
  out->set_std_error(e.std_error);
  out->set_ci95_low(e.ci95_low);
  out->set_ci95_high(e.ci95_high);
}

// The fit's options; validated. The screw lead is a placeholder until the
// run's axis is known.
absl::StatusOr<planner::IdentificationOptions> ToOptions(const v1::IdentifyRequest& request) {
  planner::IdentificationOptions o;
  o.velocity_unit = planner::VelocityUnit::kMetresPerS;  // telemetry carries platform speed
  o.lead_m = 1.0;
  if (request.half_window() != 0) o.half_window = request.half_window();
  if (request.has_min_speed_fraction()) o.min_speed_fraction = request.min_speed_fraction();
  if (request.has_min_speed_rad_s()) o.min_speed_rad_s = request.min_speed_rad_s();
  if (request.has_outlier_sigma()) o.outlier_sigma = request.outlier_sigma();
  SHUTTLE_RETURN_IF_ERROR(o.Validate());
  return o;
}

}  // namespace

absl::StatusOr<v1::IdentifyResponse> RunIdentify(ServiceContext& context,
                                                 const v1::IdentifyRequest& request,
                                                 const std::function<bool()>& cancelled) {
  if (request.run_id().empty()) {
    return base::InvalidField("run_id", "\"\"", "give the id of a recorded run");
  }
  // Bad options are refused before any record is read.
  SHUTTLE_ASSIGN_OR_RETURN(planner::IdentificationOptions options, ToOptions(request));
  SHUTTLE_ASSIGN_OR_RETURN(const v1::Run record, context.runs->GetRun(request.run_id()));
  if (record.state() == v1::RUN_STATE_RUNNING) {
    return absl::FailedPreconditionError(
        absl::StrCat("run_id = ", request.run_id(), ": the run is still running"));
  }
  if (record.telemetry_samples() > kMaxIdentifySamples) {
    return absl::FailedPreconditionError(absl::StrCat(
        "run_id = ", request.run_id(), ": ", record.telemetry_samples(),
        " telemetry samples, more than the ", kMaxIdentifySamples,
        " Identify reads; identify a shorter run (or one recorded at a lower telemetry_hz)"));
  }
  const int64_t window = 2 * static_cast<int64_t>(options.half_window) + 1;
  if (record.telemetry_samples() * window > kMaxSmoothingWork) {
    return base::InvalidField(
        "half_window", options.half_window,
        absl::StrCat("smoothing the run's ", record.telemetry_samples(), " samples over ", window,
                     " each exceeds the bound of ", kMaxSmoothingWork,
                     " sample-windows; use a smaller half window or a shorter run"));
  }
  absl::StatusOr<AxisEntry*> axis = context.axes.Find(record.axis());
  if (!axis.ok()) {
    return absl::NotFoundError(absl::StrCat("run_id = ", request.run_id(), ": its axis \"",
                                            record.axis(), "\" is not served here"));
  }
  options.lead_m = (*axis)->stage.screw.lead_m;
  options.cancelled = cancelled;
  const v1::Run& run = record;
  SHUTTLE_ASSIGN_OR_RETURN(const planner::Telemetry telemetry,
                           context.runs->ReadFitTelemetry(run.run_id(), kMaxIdentifySamples,
                                                          cancelled));
  if (cancelled()) return absl::CancelledError("identify: the call was cancelled");
  // The model the run was predicted with: its plan's stage, or the axis's.
  v1::ExecuteRequest executed;
  google::protobuf::util::JsonParseOptions parse;
  parse.ignore_unknown_fields = true;
  const bool readable =
      google::protobuf::util::JsonStringToMessage(run.request_json(), &executed, parse).ok();
  absl::StatusOr<MotionSpec> motion =
      readable ? MotionOf(context, executed)
               : absl::StatusOr<MotionSpec>(absl::DataLossError("the run's request is unreadable"));
  const planner::StageModel model =
      motion.ok() && motion->model.has_value() ? *motion->model : (*axis)->stage;

  absl::StatusOr<planner::IdentificationResult> fit = planner::IdentifyDrive(telemetry, options);
  if (absl::IsCancelled(fit.status())) return fit.status();
  if (!fit.ok()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "run_id = ", request.run_id(), ": cannot identify from its ", telemetry.time_s.size(),
        " telemetry samples: ", fit.status().message()));
  }
  if (!(fit->inertia.value > 0.0)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "run_id = ", request.run_id(), ": the fitted inertia ", fit->inertia.value,
        " kg m^2 is not physical; the run does not excite the inertia"));
  }

  v1::IdentifyResponse out;
  out.set_run_id(run.run_id());
  out.set_axis(run.axis());
  FillEstimate(fit->inertia, out.mutable_effective_inertia_kg_m2());
  FillEstimate(fit->viscous, out.mutable_viscous_damping_n_m_s_per_rad());
  FillEstimate(fit->coulomb, out.mutable_coulomb_torque_n_m());
  out.set_residual_rms_n_m(fit->residual_rms_n_m);
  out.set_r_squared(fit->r_squared);
  out.set_samples_used(fit->samples_used);
  out.set_samples_below_speed(fit->samples_below_speed);
  out.set_samples_trimmed(fit->samples_trimmed);
  out.set_speed_threshold_rad_s(fit->speed_threshold_rad_s);
  out.set_condition_number(fit->condition_number);
  out.set_model_effective_inertia_kg_m2(model.EffectiveInertia());
  out.set_model_viscous_damping_n_m_s_per_rad(model.viscous_damping_n_m_s_per_rad);
  out.set_model_coulomb_torque_n_m(model.CoulombTorque());

  // Friction cannot be negative in the stage model: a fit below zero (noise
  // on a small term) is clamped there, and said so.
  planner::StageModel identified = model;
  identified.measured_inertia_kg_m2 = fit->inertia.value;
  identified.viscous_damping_n_m_s_per_rad = std::max(0.0, fit->viscous.value);
  identified.measured_coulomb_n_m = std::max(0.0, fit->coulomb.value);
  if (fit->viscous.value < 0.0 || fit->coulomb.value < 0.0) {
    out.add_warnings("a friction term fitted below zero is set to 0 in identified_stage");
  }
  *out.mutable_identified_stage() = ToWire(identified);

  if (!motion.ok()) {
    out.add_warnings(absl::StrCat("no predictions: the run's settings: ", motion.status().message()));
    return out;
  }
  // The drive overhead the run was predicted with (its summary's: a run
  // recorded before the drive timing existed has 0, as it was predicted),
  // so the model's prediction here is the run's.
  planner::VendorSettings settings = motion->settings;
  settings.timing.per_move_overhead_ms = run.summary().per_move_overhead_ms();
  absl::StatusOr<planner::VendorPrediction> before =
      planner::PredictVendorCycle(model, planner::EnvelopeOptions{}, settings);
  absl::StatusOr<planner::VendorPrediction> after =
      planner::PredictVendorCycle(identified, planner::EnvelopeOptions{}, settings);
  const double measured = run.summary().measured_cycle_hz();
  out.set_measured_cycle_hz(measured);
  if (before.ok()) {
    out.set_model_predicted_cycle_hz(before->predicted_cycle_hz);
    if (measured > 0.0) out.set_model_rate_error(measured / before->predicted_cycle_hz - 1.0);
  }
  if (after.ok()) {
    out.set_modelled_per_move_overhead_ms(after->per_move_overhead_ms);
    // The overhead the measured rate implies with the identified mechanics.
    const double implied_ms =
        measured > 0.0 ? 1e3 * (0.5 / measured - after->move_time_s - 1e-3 * settings.dwell_ms)
                       : -1.0;
    if (implied_ms >= 0.0) {
      out.set_identified_per_move_overhead_ms(implied_ms);
    } else if (measured > 0.0) {
      out.add_warnings(absl::StrCat(
          "the measured rate is above what the identified model gives with no per-move "
          "overhead (", after->predicted_cycle_hz, " Hz with ", after->per_move_overhead_ms,
          " ms): no overhead fitted"));
    }
    out.set_identified_predicted_cycle_hz(after->predicted_cycle_hz);
    if (measured > 0.0) out.set_identified_rate_error(measured / after->predicted_cycle_hz - 1.0);
  } else {
    out.add_warnings(absl::StrCat("prediction with the identified model: ",
                                  after.status().message()));
  }
  return out;
}

}  // namespace shuttle::server
