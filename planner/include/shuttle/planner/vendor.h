// Vendor settings of an integrated servo (Teknic ClearPath-SC and the like)
// and the prediction of the cycle rate the motor really achieves with them
// (METHOD.md §4, "Predicting what the motor really does").
//
// The vendor's move generator runs a trapezoid at the commanded limits. Where
// the torque envelope cannot supply the commanded acceleration the axis lags
// and the move ends later; the prediction integrates min(a_cmd, drive
// envelope) up to the velocity limit and min(a_cmd, braking envelope) down to
// rest at the stroke, in closed form, plus what the drive adds to every move
// (RAS delay, Move Done: drive_timing.h) and the dwell. Beside the point it
// gives a band: the rates over the documented range of the timing values the
// settings leave unset.
#pragma once

#include <cstdint>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/drive_timing.h"
#include "shuttle/base/vendor_defaults.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/stage.h"

namespace shuttle::planner {

// The defaults of a vendor move's dwell and extra delay [ms]
// (shuttle/base/vendor_defaults.h: the clients fill them too).
inline constexpr double kDefaultMoveDoneDelayMs = base::kDefaultMoveDoneDelayMs;
inline constexpr double kDefaultDwellMs = base::kDefaultDwellMs;

// Bound on a dwell or per-move delay [ms].
inline constexpr double kMaxDelayMs = 60000.0;

// Checks a dwell or delay [ms] is in [0, kMaxDelayMs]; `field` names it.
absl::Status ValidateDelayMs(const char* field, double ms);

struct VendorSettings {
  int64_t distance_counts = 0;  // [counts] one-way move, > 0
  double vel_limit_rpm = 0.0;   // [rpm] > 0, <= the motor's speed limit
  double acc_limit_rpm_s = 0.0; // [rpm/s] > 0
  double dwell_ms = kDefaultDwellMs;                    // [ms] >= 0, after each move
  double move_done_delay_ms = kDefaultMoveDoneDelayMs;  // [ms] >= 0, extra per move
  DriveTimingSettings timing;  // the drive's RAS delay, Move Done, or a calibrated overhead

  absl::Status Validate(const MotorModel& motor) const;
};

// The resolution the drive takes its limits in: whole rpm and rpm/s (what
// ClearView and the sFoundation examples program; the drive's own units are
// finer, so this is what a user can type).
inline constexpr double kVelLimitResolutionRpm = 1.0;   // [rpm]
inline constexpr double kAccLimitResolutionRpmS = 1.0;  // [rpm/s]

// Returns `settings` with the limits rounded down to the drive's resolution
// (down: never faster or harder than planned, so followable settings stay
// followable), at least one step, and the velocity limit at most the
// motor's speed limit.
VendorSettings RoundForDrive(VendorSettings settings, const MotorModel& motor);

// Converts a stroke [m] to encoder counts (rounded to the nearest count).
int64_t StrokeToCounts(const StageModel& stage, double stroke_m);
// Converts encoder counts to a stroke [m].
double CountsToStroke(const StageModel& stage, int64_t counts);

struct VendorPrediction {
  double predicted_cycle_hz = 0.0;   // [Hz] out and back, with the drive's overhead and the dwell
  double predicted_cycle_hz_low = 0.0;   // [Hz] the band's slow end (unset timing at its slowest)
  double predicted_cycle_hz_high = 0.0;  // [Hz] the band's fast end
  double per_move_overhead_ms = 0.0;     // [ms] what the drive adds per move beyond move_time_s
  bool overhead_given = false;           // per_move_overhead_ms came from the settings
  DriveTimingValues timing;              // the values of the point prediction
  double move_time_s = 0.0;          // [s] one move, rest to rest, as the axis really runs it
  double commanded_move_time_s = 0.0;// [s] one move of the commanded trapezoid
  double peak_speed_rpm = 0.0;       // [rpm] the highest speed reached
  double cruise_time_s = 0.0;        // [s] at the velocity limit, per move
  bool envelope_limits_acceleration = false;  // the drive envelope fell below a_cmd on the way up
  bool envelope_limits_braking = false;       // the braking envelope fell below a_cmd
  BindingConstraint binding;
};

// Returns the cycle rate [Hz] of moves of `move_time_s` [s] with a
// per-move overhead and dwell [s].
double CycleHzOf(double move_time_s, double overhead_s, double dwell_s);

// Predicts the real cycle rate of the motor running `settings` on `stage`.
absl::StatusOr<VendorPrediction> PredictVendorCycle(const StageModel& stage,
                                                    const EnvelopeOptions& envelope_options,
                                                    const VendorSettings& settings);
// The same on an envelope already built for `stage` (one per Plan): the
// settings and the travel are checked, the stage is taken as valid.
absl::StatusOr<VendorPrediction> PredictVendorCycle(const StageModel& stage,
                                                    const TorqueEnvelope& envelope,
                                                    const VendorSettings& settings);
// The same for a stroke already checked [rad], on a prebuilt envelope.
VendorPrediction PredictVendorCycle(const TorqueEnvelope& envelope, double stroke_rad,
                                    const VendorSettings& settings);

// Returns `acceleration` [rad/s^2] capped at `limit` [rad/s^2]: each piece
// split where it crosses the limit.
AffineSegments CapAcceleration(const AffineSegments& acceleration, double limit);

}  // namespace shuttle::planner
