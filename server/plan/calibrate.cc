// One measured rate re-anchors the prediction: the fitted per-move overhead.
#include "shuttle/server/plan/calibrate.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "shuttle/server/motion/execution.h"
#include "shuttle/server/plan/plan.h"
#include "shuttle/server/wire/wire_paths.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/vendor.h"
#include "spdlog/spdlog.h"

namespace shuttle::server {
namespace {

// [m] The paper's reference strokes: the default re-predictions.
constexpr double kReferenceStrokesM[] = {0.015, 0.02, 0.03, 0.04, 0.05, 0.075, 0.10};

// The settings' fields as the request holds them (VendorSettings holds the
// drive timing flat).
constexpr FieldOrigin kSettingsOrigins[] = {{"", "vendor_settings"}, {"timing", "vendor_settings"}};

}  // namespace

absl::StatusOr<CalibrateResult> RunCalibrate(ServiceContext& context, const CalibrateCall& call) {
  const double measured_hz = call.measured_cycle_hz;
  // The stage and drive timing the settings ran with: the axis's, or the request's stage.
  const AxisEntry* axis = nullptr;
  if (!call.axis.empty()) {
    SHUTTLE_ASSIGN_OR_RETURN(AxisEntry* found, context.axes.Find(call.axis));
    axis = found;
  }
  SHUTTLE_ASSIGN_OR_RETURN(const planner::StageModel stage,
                           call.stage(axis != nullptr ? &axis->stage : nullptr));
  // The options as a Plan checks them, report models included.
  const planner::ServoOptions& options = call.servo;
  SHUTTLE_RETURN_IF_ERROR(ReportOptionsFor(call.reports, &stage.motor).status());
  planner::VendorSettings settings = call.settings;
  settings.timing = settings.timing.Or(options.timing);
  if (axis != nullptr) {
    const hal::AxisDescription described = axis->axis->Describe();
    settings = WithAxisTiming(settings, described);
    const hal::VendorMove move{settings.distance_counts, settings.vel_limit_rpm,
                               settings.acc_limit_rpm_s, settings.dwell_ms, 1};
    SHUTTLE_RETURN_IF_ERROR(
        FromRequest(hal::ValidateVendorMove(described, move), kSettingsOrigins));
  }
  // The modelled overhead, uncorrected: this is what is fitted.
  settings.timing.per_move_overhead_ms.reset();
  settings.timing.overhead_correction_ms.reset();
  SHUTTLE_RETURN_IF_ERROR(FromRequest(settings.Validate(stage.motor), kSettingsOrigins));
  absl::StatusOr<planner::VendorPrediction> predicted =
      planner::PredictVendorCycle(stage, options.planner.envelope, settings);
  if (!predicted.ok()) {
    return FromRequest(predicted.status(), {{"stage", "stage"},
                                            {"torque_level", "options.torque_level"},
                                            {"vendor_settings", "vendor_settings"},
                                            {"vendor_settings.timing", "vendor_settings"}});
  }
  const planner::VendorPrediction& modelled = *predicted;
  SHUTTLE_ASSIGN_OR_RETURN(const planner::TorqueEnvelope envelope,
                           planner::TorqueEnvelope::Create(stage, options.planner.envelope));

  // The bounds: these settings with no drive overhead, and the stroke's
  // time-optimal move, both with the programmed dwell.
  const double dwell_s = 1e-3 * settings.dwell_ms;
  const double stroke_rad =
      planner::CountsToStroke(stage, settings.distance_counts) / stage.MetresPerRadian();
  const double zero_overhead_hz = planner::CycleHzOf(modelled.move_time_s, 0.0, dwell_s);
  const double time_optimal_hz = planner::CycleHzOf(
      planner::SolveTimeOptimalMove(envelope, stroke_rad).move_time_s, 0.0, dwell_s);
  if (measured_hz > time_optimal_hz) {
    return base::FieldOutOfRange(
        "measured_cycle_hz", measured_hz,
        absl::StrCat("above ", time_optimal_hz, " Hz, the time-optimal rate of a ",
                     settings.distance_counts, "-count stroke with a ", settings.dwell_ms,
                     " ms dwell on this stage: no motor with this curve can run it"));
  }
  if (measured_hz > zero_overhead_hz) {
    return base::FieldOutOfRange(
        "measured_cycle_hz", measured_hz,
        absl::StrCat("above ", zero_overhead_hz,
                     " Hz, what these settings give under the motor model with no drive overhead "
                     "at all (the time-optimal bound is ",
                     time_optimal_hz,
                     " Hz): the motor or the stage is stronger than its model; identify a "
                     "recorded run first"));
  }
  const double overhead_ms = 1e3 * (0.5 / measured_hz - modelled.move_time_s - dwell_s);
  if (overhead_ms > planner::kMaxCalibratedOverheadMs) {
    const double slowest_hz =
        planner::CycleHzOf(modelled.move_time_s, 1e-3 * planner::kMaxCalibratedOverheadMs, dwell_s);
    return base::FieldOutOfRange(
        "measured_cycle_hz", measured_hz,
        absl::StrCat("implies ", overhead_ms, " ms per move; a drive adds [0, ",
                     planner::kMaxCalibratedOverheadMs, "] ms (its top RAS delay and verify "
                     "time), so these settings run in [", slowest_hz, ", ", zero_overhead_hz,
                     "] Hz: the rate measured was held up by something else (a stall, a paused "
                     "host, a mistyped rate)"));
  }

  CalibrateResult out;
  const double correction_ms = overhead_ms - modelled.per_move_overhead_ms;
  out.per_move_overhead_ms = overhead_ms;
  out.modelled_overhead_ms = modelled.per_move_overhead_ms;
  out.overhead_correction_ms = correction_ms;
  out.modelled_cycle_hz = modelled.predicted_cycle_hz;
  out.zero_overhead_cycle_hz = zero_overhead_hz;
  out.time_optimal_cycle_hz = time_optimal_hz;
  std::vector<double> strokes = call.strokes_m;
  if (strokes.empty()) strokes.assign(std::begin(kReferenceStrokesM), std::end(kReferenceStrokesM));
  for (size_t i = 0; i < strokes.size(); ++i) {
    const std::string field = absl::StrCat("strokes_m[", i, "]");
    SHUTTLE_RETURN_IF_ERROR(planner::ValidateStroke(stage, strokes[i], field.c_str()));
    planner::VendorSettings family = settings;
    family.distance_counts = planner::StrokeToCounts(stage, strokes[i]);
    if (family.distance_counts < 1) {
      return base::InvalidField(field, strokes[i], "shorter than one encoder count");
    }
    const double angle = planner::CountsToStroke(stage, family.distance_counts) /
                         stage.MetresPerRadian();
    const planner::VendorPrediction before = planner::PredictVendorCycle(envelope, angle, family);
    family.timing.overhead_correction_ms = correction_ms;
    const planner::VendorPrediction after = planner::PredictVendorCycle(envelope, angle, family);
    out.predictions.push_back(StrokePrediction{strokes[i], family.distance_counts,
                                               after.predicted_cycle_hz,
                                               before.predicted_cycle_hz});
  }
  if (call.save && axis != nullptr) {
    CalibrationRecord c;
    c.axis = axis->name;
    c.per_move_overhead_ms = overhead_ms;
    c.overhead_correction_ms = correction_ms;
    c.source = absl::StrCat("measured rate ", measured_hz, " Hz");
    c.vendor_settings = settings;
    c.measured_cycle_hz = measured_hz;
    SHUTTLE_ASSIGN_OR_RETURN(out.saved, context.runs->SaveCalibrationRecord(
                                            std::move(c), kMaxSavedCalibrations));
    std::lock_guard<std::mutex> lock(context.calibrations_mutex);
    context.latest_calibrations[axis->name] = out.saved;
  }
  return out;
}

absl::StatusOr<ListPage<CalibrationRecord>> RunListCalibrationPage(
    ServiceContext& context, const std::string& axis, int page_size,
    const std::optional<ListCursor>& after) {
  if (!axis.empty()) SHUTTLE_RETURN_IF_ERROR(context.axes.Find(axis).status());
  return context.runs->ListCalibrationPage(axis, page_size, after);
}

}  // namespace shuttle::server
