// The Calibrate use case on core types: one measured rate of some vendor
// settings, and what it fits and re-predicts. No proto here.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/server/plan/plan_types.h"
#include "shuttle/server/records/calibration_record.h"

namespace shuttle::server {

// Bounds of a request.
inline constexpr double kMaxMeasuredCycleHz = 1000.0;  // [Hz]
inline constexpr int kMaxCalibrationStrokes = 1000;

// The stage the settings ran on: the request's, resolved over `axis_stage`
// when they ran on an axis, else over the server's default stage (the wire
// layer makes it: the stage is described in the request's terms).
using CalibrationStage =
    std::function<absl::StatusOr<planner::StageModel>(const planner::StageModel* axis_stage)>;

struct CalibrateCall {
  std::string axis;                  // empty: no axis (the request's stage)
  CalibrationStage stage;
  planner::ServoOptions servo;       // validated
  ReportRequest reports;             // checked on the stage's motor, as a Plan checks them
  planner::VendorSettings settings;  // what ran
  double measured_cycle_hz = 0.0;    // [Hz] in (0, 1000]
  std::vector<double> strokes_m;     // [m] re-predict these; empty: the reference strokes
  bool save = false;                 // needs `axis`
};

struct StrokePrediction {
  double stroke_m = 0.0;             // [m]
  int64_t distance_counts = 0;       // [counts]
  double predicted_cycle_hz = 0.0;   // [Hz] with the correction
  double modelled_cycle_hz = 0.0;    // [Hz] with the modelled overhead
};

struct CalibrateResult {
  double per_move_overhead_ms = 0.0;    // [ms] fitted
  double modelled_overhead_ms = 0.0;    // [ms]
  double overhead_correction_ms = 0.0;  // [ms]
  double modelled_cycle_hz = 0.0;       // [Hz]
  double zero_overhead_cycle_hz = 0.0;  // [Hz]
  double time_optimal_cycle_hz = 0.0;   // [Hz]
  std::vector<StrokePrediction> predictions;
  std::optional<CalibrationRecord> saved;
};

}  // namespace shuttle::server
