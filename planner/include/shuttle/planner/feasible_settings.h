// Feasible vendor settings (METHOD.md §5): the velocity and acceleration
// limits of an integrated servo whose commanded trapezoid the torque
// envelope can follow at every speed, so the axis runs the command exactly
// (no tracking lag), chosen to maximise the cycle rate for a stroke; and the
// check whether given settings can be followed.
//
// A trapezoid at acceleration a_cmd up to the velocity limit v is followed
// when a_cmd <= alpha_max(w) for every w in [0, v] (accelerating) and
// a_cmd <= the braking envelope for every w in [0, v] (braking). The braking
// envelope is never below the drive envelope, so the largest followable
// acceleration for a velocity limit v is a(v) = min over [0, v] of the drive
// acceleration, and the best pair is found by a 1-D search over v of the
// closed-form trapezoid move time.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/motor.h"
#include "shuttle/planner/servo_options.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {

// Relative margin by which the planned acceleration limit stays below the
// envelope's minimum, so unit conversions (rpm/s) never push it above.
inline constexpr double kFollowableMargin = 1e-9;

struct FeasibleSettingsRequest {
  double stroke_m = 0.04;  // [m] one way, in [kMinStrokeM, kMaxStrokeM] and within the travel
  // The dwell, delay and drive timing the settings run with, and the
  // envelope's options (which manufacturer curve, friction or not).
  ServoOptions options;
  // Round the limits down to what the drive takes (RoundForDrive, vendor.h)
  // and report the rates of those; false: the exact optimum (to check it).
  bool round_for_drive = true;

  // Checks every field against `stage`; messages name the field and value.
  absl::Status Validate(const StageModel& stage) const;
  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

struct FeasibleSettings {
  VendorSettings settings;      // what to program: counts, limits, dwell, delay
  double cycle_hz = 0.0;        // [Hz] the commanded trapezoid's rate, with the overheads
  double move_time_s = 0.0;     // [s] one commanded (and followed) move
  double peak_speed_rpm = 0.0;  // [rpm] the trapezoid's top speed
  bool cruises = false;         // the move reaches the velocity limit (a trapezoid, not a triangle)
  // [Hz] the time-optimal rate for the same (count-rounded) stroke and the
  // same per-move overheads (dwell and move-done delay).
  double time_optimal_cycle_hz = 0.0;
  double shortfall = 0.0;       // [-] 1 - cycle_hz / time_optimal_cycle_hz, >= 0
  VendorPrediction prediction;  // PredictVendorCycle on `settings`: no lag expected
  BindingConstraint binding;    // the envelope (or floor) at the speed where a(v) is set
};

// Finds the followable (velocity limit, acceleration limit) pair that
// maximises the cycle rate for the request's stroke on `stage`.
absl::StatusOr<FeasibleSettings> PlanFeasibleSettings(const StageModel& stage,
                                                      const FeasibleSettingsRequest& request);
// The same on an envelope built for `stage` with the request's torque level
// and friction (precondition, like `stage` being valid).
absl::StatusOr<FeasibleSettings> PlanFeasibleSettings(const StageModel& stage,
                                                      const TorqueEnvelope& envelope,
                                                      const FeasibleSettingsRequest& request);

// Returns the largest followable acceleration a(v) [rad/s^2] for a velocity
// limit `speed_rad_s` [rad/s]: the minimum of the drive acceleration over
// [0, speed], clipped at 0 (at a jump of the envelope, the value left of it
// counts at the jump).
double FollowableAcceleration(const TorqueEnvelope& envelope, double speed_rad_s);

// Whether the motor can follow given settings, and where it cannot.
struct Followability {
  bool followable = true;                  // a_cmd within both envelopes on [0, vel limit]
  double acceleration_margin_rpm_s = 0.0;  // [rpm/s] min over [0, vel limit] of drive - a_cmd
  // [rpm] the first failing speed range, where a_cmd exceeds the drive
  // envelope: from its lowest speed to where it ends (both 0 when followable).
  double first_failing_speed_rpm = 0.0;
  double failing_until_rpm = 0.0;
  bool braking_fails = false;              // a_cmd also exceeds the braking envelope somewhere
  double first_braking_failure_rpm = 0.0;  // [rpm] lowest such speed (0 when it does not)
  BindingConstraint binding;  // torque_envelope / torque_floor where it fails, else none
};

// Checks whether the commanded trapezoid of `settings` can be followed on
// `envelope` at every speed up to the velocity limit (a short move that
// stays below the limit needs only its own peak: compare with the range).
Followability CheckFollowable(const TorqueEnvelope& envelope, const VendorSettings& settings);
// Checks the same after validating the settings and building the stage's envelope.
absl::StatusOr<Followability> CheckFollowable(const StageModel& stage,
                                              const EnvelopeOptions& envelope_options,
                                              const VendorSettings& settings);

}  // namespace shuttle::planner
