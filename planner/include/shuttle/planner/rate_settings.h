// Vendor settings for a target rate: "I need 2 Hz at 4 cm". The gentlest
// trapezoid an integrated servo runs whose predicted rate (vendor.h, with
// the drive's per-move timing of drive_timing.h and the dwell) equals the
// requested one.
//
// For a commanded move time T over an angle theta, the trapezoid with the
// lowest acceleration is the triangle (v = 2 theta / T, a = 4 theta / T^2);
// at the motor's speed cap it is the trapezoid at the cap,
// a = v^2 / (v T - theta). Lowest acceleration is also lowest peak inertial
// torque. When the envelope cannot follow that command at its top speed, a
// lower velocity limit with the higher acceleration that keeps T is taken,
// the highest such limit the envelope follows everywhere (feasible_settings.h,
// scanned with the envelope's knots, since the followable limits need not be
// one interval); when none is followable the gentlest command stands and the
// prediction includes the lag. T is then solved so the prediction of the
// settings as the drive takes them (RoundForDrive) equals the target within
// kRateTolerance: over the followable move times alone whenever they reach
// the rate (a command followed at T is followed at any longer T, where the
// prediction falls strictly), else over the lagging ones.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/servo_options.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {

// [-] How close the predicted rate of settings for a target rate is to it.
inline constexpr double kRateTolerance = 0.005;

struct RateSettingsRequest {
  double stroke_m = 0.04;                               // [m] one way
  double cycle_hz = 2.0;                                // [Hz] the rate to keep
  // The dwell, delay and drive timing the settings run with (the envelope
  // is the caller's).
  ServoOptions options;

  // Checks every field against `stage`; messages name the field and value.
  absl::Status Validate(const StageModel& stage) const;
  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

struct RateSettings {
  VendorSettings settings;      // what to program, rounded as the drive takes it
  VendorPrediction prediction;  // of `settings`
  double rate_error = 0.0;      // [-] predicted / requested - 1, within +-kRateTolerance
  bool followable = false;      // the envelope follows the command at every speed (no lag)
  BindingConstraint binding;    // what shaped the settings
};

// Finds the gentlest settings whose prediction keeps the request's rate on
// `envelope` (built for `stage`). OUT_OF_RANGE "cycle_hz = ..." when no
// settings reach it (too fast for the stroke, or no time left for a move
// after the dwell and the drive's overhead).
absl::StatusOr<RateSettings> PlanSettingsForRate(const StageModel& stage,
                                                 const TorqueEnvelope& envelope,
                                                 const RateSettingsRequest& request);

}  // namespace shuttle::planner
