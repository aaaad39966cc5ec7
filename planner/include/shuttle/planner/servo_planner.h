// The integrated-servo planner (METHOD.md §4): "keep the stroke, find the
// rate". The max cycle rate for a stroke, the stroke for a rate, the vendor
// settings to program and the rate the motor will really achieve with them.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/planner_options.h"
#include "shuttle/planner/servo_options.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {

struct ServoPlan {
  double cycle_hz = 0.0;          // [Hz] the max-trajectory rate for the stroke
  double exact_cycle_hz = 0.0;    // [Hz] max-rate plans: the rate in physical mode (closed form)
  double stroke_m = 0.0;          // [m] one way
  double peak_speed_rpm = 0.0;    // [rpm] at the end of the accelerating quarter
  bool reaches_speed_cap = false;
  bool leans_on_torque_floor = false;  // part of the motion ran on the model's torque floor
  BindingConstraint binding;
  VendorSettings vendor_settings;  // what to program: counts, limits, dwell, delay
  VendorPrediction prediction;     // what the motor will do with those settings
};

// Keep the stroke, find the max rate.
struct MaxRateRequest {
  double stroke_m = 0.04;  // [m] one way
  ServoOptions options;

  // The options, then the stroke against its bounds and the travel.
  absl::Status Validate(const StageModel& stage) const;
  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

// The longest stroke at a rate.
struct StrokeForRateRequest {
  double cycle_hz = 2.0;  // [Hz]
  ServoOptions options;

  absl::Status Validate() const;
  std::string ToString() const;
};

// The highest cycle rate [Hz] at which the max trajectory covers the
// request's stroke: the root of D_max(f) = D, bracketed (paper mode) or
// inverted in closed form (physical mode).
absl::StatusOr<ServoPlan> PlanMaxRate(const StageModel& stage, const MaxRateRequest& request);

// The max-trajectory stroke D_max(f) [m] at the request's rate.
absl::StatusOr<ServoPlan> PlanStrokeForRate(const StageModel& stage,
                                            const StrokeForRateRequest& request);

// The same on an envelope already built for `stage` with
// `request.options.planner.envelope` (one envelope per Plan, shared by its
// reports). Preconditions: `stage` and the request's options are valid (the
// overloads above check them); the stroke or rate is checked here.
absl::StatusOr<ServoPlan> PlanMaxRate(const StageModel& stage, const TorqueEnvelope& envelope,
                                      const MaxRateRequest& request);
absl::StatusOr<ServoPlan> PlanStrokeForRate(const StageModel& stage, const TorqueEnvelope& envelope,
                                            const StrokeForRateRequest& request);

// The max cycle rate [Hz] alone (no vendor settings, no prediction) for
// `stroke_m` on `envelope`, in the mode and nodes of `options`; the errors
// of PlanMaxRate.
absl::StatusOr<double> MaxRateHz(const StageModel& stage, const TorqueEnvelope& envelope,
                                 double stroke_m, const PlannerOptions& options);

// Bounds on request values the planners accept.
inline constexpr double kMinCycleHz = 1e-4;    // [Hz] a period under 3 hours
inline constexpr double kMaxCycleHz = 1000.0;  // [Hz]
inline constexpr double kMinStrokeM = 1e-6;    // [m]
inline constexpr double kMaxStrokeM = 100.0;   // [m]

// Checks a stroke [m] against its bounds and the stage travel (OUT_OF_RANGE past it).
absl::Status ValidateStroke(const StageModel& stage, double stroke_m, const char* field);
// Checks a cycle rate [Hz].
absl::Status ValidateCycleRate(double cycle_hz, const char* field);

}  // namespace shuttle::planner
