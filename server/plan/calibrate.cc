// One measured rate re-anchors the prediction: the fitted per-move overhead.
#include "shuttle/server/plan/calibrate.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "shuttle/server/wire/conversion.h"
#include "shuttle/server/motion/execution.h"
#include "shuttle/server/wire/plan_wire.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/vendor.h"
#include "spdlog/spdlog.h"

namespace shuttle::server {
namespace {

// [m] The paper's reference strokes: the default re-predictions.
constexpr double kReferenceStrokesM[] = {0.015, 0.02, 0.03, 0.04, 0.05, 0.075, 0.10};
// Bounds of a request.
constexpr double kMaxMeasuredHz = 1000.0;  // [Hz]
constexpr int kMaxStrokes = 1000;
constexpr int kMaxListed = 1000;

// The settings' fields as the request holds them (VendorSettings holds the
// drive timing flat).
constexpr FieldOrigin kSettingsOrigins[] = {{"", "vendor_settings"}, {"timing", "vendor_settings"}};

}  // namespace

void LoadLatestCalibrations(ServiceContext& context) {
  for (const std::string& axis : context.axes.Names()) {
    absl::StatusOr<std::vector<v1::Calibration>> latest = context.runs->ListCalibrations(axis, 1);
    std::optional<v1::Calibration> found;
    if (!latest.ok()) {
      spdlog::warn("axis {}: its saved calibration cannot be read ({}); predicting without it",
                   axis, std::string(latest.status().message()));
    } else if (!latest->empty()) {
      found = latest->front();
    }
    std::lock_guard<std::mutex> lock(context.calibrations_mutex);
    context.latest_calibrations[axis] = std::move(found);
  }
}

std::optional<v1::Calibration> LatestCalibration(ServiceContext& context, const std::string& axis) {
  std::lock_guard<std::mutex> lock(context.calibrations_mutex);
  if (auto it = context.latest_calibrations.find(axis); it != context.latest_calibrations.end()) {
    return it->second;
  }
  return std::nullopt;
}

std::optional<double> CalibrationCorrectionMs(ServiceContext& context, const std::string& axis) {
  const std::optional<v1::Calibration> latest = LatestCalibration(context, axis);
  if (!latest.has_value()) return std::nullopt;
  return latest->overhead_correction_ms();
}

absl::StatusOr<v1::CalibrateResponse> RunCalibrate(ServiceContext& context,
                                                   const v1::CalibrateRequest& request) {
  const double measured_hz = request.measured_cycle_hz();
  if (!(std::isfinite(measured_hz) && measured_hz > 0.0 && measured_hz <= kMaxMeasuredHz)) {
    return base::InvalidField("measured_cycle_hz", measured_hz,
                              absl::StrCat("must be in (0, ", kMaxMeasuredHz, "] Hz"));
  }
  if (request.strokes_m_size() > kMaxStrokes) {
    return base::InvalidField(
        "strokes_m", absl::StrCat(request.strokes_m_size(), " strokes, more than ", kMaxStrokes));
  }
  if (request.save() && request.axis().empty()) {
    return base::InvalidField("axis", "''",
                              "saving (save = true) needs the axis the settings ran on");
  }
  // An empty stage message is no stage (the clients send one unset).
  const bool stage_given = request.has_stage() && request.stage().ByteSizeLong() > 0;
  if (!request.axis().empty() && stage_given) {
    // A calibration saved for an axis must be fitted on the axis's own
    // stage, or it would absorb the difference (as an executed sweep refuses
    // a load the axis does not carry).
    return base::InvalidField("stage",
                              "give no stage with an axis; the axis's own stage (load and motor "
                              "included) predicts the settings that ran on it");
  }
  // The stage and drive timing the settings ran with: the axis's, or the request's stage.
  const AxisEntry* axis = nullptr;
  if (!request.axis().empty()) {
    SHUTTLE_ASSIGN_OR_RETURN(AxisEntry* found, context.axes.Find(request.axis()));
    axis = found;
  }
  SHUTTLE_ASSIGN_OR_RETURN(
      const planner::StageModel stage,
      axis != nullptr ? ResolveStageOver(request.stage(), context.catalog, axis->stage)
                      : ResolveStage(request.stage(), context.catalog, DefaultStageName(context)));
  // The options as a Plan checks them, report models included.
  SHUTTLE_ASSIGN_OR_RETURN(const planner::ServoOptions options, ToServoOptions(request.options()));
  SHUTTLE_RETURN_IF_ERROR(ToReportOptions(request.options(), &stage.motor).status());
  planner::VendorSettings settings = FromWire(request.vendor_settings());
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

  v1::CalibrateResponse out;
  const double correction_ms = overhead_ms - modelled.per_move_overhead_ms;
  out.set_per_move_overhead_ms(overhead_ms);
  out.set_modelled_overhead_ms(modelled.per_move_overhead_ms);
  out.set_overhead_correction_ms(correction_ms);
  out.set_modelled_cycle_hz(modelled.predicted_cycle_hz);
  out.set_zero_overhead_cycle_hz(zero_overhead_hz);
  out.set_time_optimal_cycle_hz(time_optimal_hz);
  std::vector<double> strokes(request.strokes_m().begin(), request.strokes_m().end());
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
    v1::StrokePrediction* p = out.add_predictions();
    p->set_stroke_m(strokes[i]);
    p->set_distance_counts(family.distance_counts);
    p->set_predicted_cycle_hz(after.predicted_cycle_hz);
    p->set_modelled_cycle_hz(before.predicted_cycle_hz);
  }
  if (request.save()) {
    v1::Calibration c;
    c.set_axis(axis->name);
    c.set_per_move_overhead_ms(overhead_ms);
    c.set_overhead_correction_ms(correction_ms);
    c.set_source(absl::StrCat("measured rate ", measured_hz, " Hz"));
    *c.mutable_vendor_settings() = ToWire(settings);
    c.set_measured_cycle_hz(measured_hz);
    SHUTTLE_ASSIGN_OR_RETURN(*out.mutable_saved(),
                             context.runs->SaveCalibration(std::move(c), kMaxSavedCalibrations));
    std::lock_guard<std::mutex> lock(context.calibrations_mutex);
    context.latest_calibrations[axis->name] = out.saved();
  }
  return out;
}

absl::StatusOr<v1::ListCalibrationsResponse> RunListCalibrations(
    ServiceContext& context, const v1::ListCalibrationsRequest& request) {
  if (!request.axis().empty()) SHUTTLE_RETURN_IF_ERROR(context.axes.Find(request.axis()).status());
  SHUTTLE_ASSIGN_OR_RETURN(std::vector<v1::Calibration> all,
                           context.runs->ListCalibrations(request.axis(), kMaxListed));
  v1::ListCalibrationsResponse out;
  for (v1::Calibration& c : all) *out.add_calibrations() = std::move(c);
  return out;
}

}  // namespace shuttle::server
