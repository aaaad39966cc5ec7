// Vendor settings, counts conversion and the closed-form prediction of the
// cycle rate an integrated servo achieves with given settings.
#include "shuttle/planner/vendor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/root_finding.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// The lowest value of `segments` over [0, speed] (affine pieces: check the ends).
double MinOver(const AffineSegments& segments, double speed) {
  double lowest = segments.front().At(0.0);
  for (const AffineSegment& s : segments) {
    if (s.speed_lo > speed) break;
    lowest = std::min({lowest, s.At(s.speed_lo), s.At(std::min(s.speed_hi, speed))});
  }
  return lowest;
}

// Duration [s] of a rest-to-rest trapezoid over `angle` [rad] at the given limits.
double TrapezoidMoveTime(double angle, double v_max, double a_max) {
  if (angle * a_max >= v_max * v_max) return angle / v_max + v_max / a_max;
  return 2.0 * std::sqrt(angle / a_max);
}

}  // namespace

absl::Status ValidateDelayMs(const char* field, double ms) {
  if (std::isfinite(ms) && ms >= 0.0 && ms <= kMaxDelayMs) return absl::OkStatus();
  return base::InvalidField(field, ms, absl::StrCat("must be in [0, ", kMaxDelayMs, "] ms"));
}

absl::Status VendorSettings::Validate(const MotorModel& motor) const {
  if (distance_counts <= 0 || distance_counts > INT32_MAX) {
    return base::InvalidField("distance_counts", distance_counts, "must be in [1, 2^31 - 1]");
  }
  if (!(std::isfinite(vel_limit_rpm) && vel_limit_rpm >= 0.01 &&
        vel_limit_rpm <= motor.max_speed_rpm)) {
    return base::InvalidField("vel_limit_rpm", vel_limit_rpm,
                              absl::StrCat("must be >= 0.01 and <= the motor's speed limit of ",
                                           motor.max_speed_rpm, " rpm"));
  }
  if (!(std::isfinite(acc_limit_rpm_s) && acc_limit_rpm_s >= 0.01 && acc_limit_rpm_s <= 1e12)) {
    return base::InvalidField("acc_limit_rpm_s", acc_limit_rpm_s, "must be in [0.01, 1e12]");
  }
  SHUTTLE_RETURN_IF_ERROR(ValidateDelayMs("dwell_ms", dwell_ms));
  SHUTTLE_RETURN_IF_ERROR(ValidateDelayMs("move_done_delay_ms", move_done_delay_ms));
  SHUTTLE_RETURN_IF_ERROR(base::InField("timing", timing.Validate()));
  // The whole per-move overhead stays within its bound: the extra delay,
  // with the drive's own at most and a calibration's correction added.
  const double most_ms = move_done_delay_ms + kMaxRasDelayMs + kMaxMoveDoneVerifyMs +
                         std::max(0.0, timing.overhead_correction_ms.value_or(0.0));
  if (!timing.per_move_overhead_ms && most_ms > kMaxPerMoveOverheadMs) {
    return base::FieldOutOfRange(
        "move_done_delay_ms", move_done_delay_ms,
        absl::StrCat("with the drive's own delays (up to ", kMaxRasDelayMs + kMaxMoveDoneVerifyMs,
                     " ms) and a calibration correction of ",
                     timing.overhead_correction_ms.value_or(0.0), " ms, a move's overhead could "
                     "reach ", most_ms, " ms, past the bound of ", kMaxPerMoveOverheadMs, " ms"));
  }
  return absl::OkStatus();
}

VendorSettings RoundForDrive(VendorSettings s, const MotorModel& motor) {
  // A relative hair up first, so a value a unit conversion left just under
  // a whole step keeps it.
  const auto down = [](double value, double step) {
    return std::max(step, step * std::floor(value / step * (1.0 + 1e-12)));
  };
  s.vel_limit_rpm = std::min(down(s.vel_limit_rpm, kVelLimitResolutionRpm), motor.max_speed_rpm);
  s.acc_limit_rpm_s = down(s.acc_limit_rpm_s, kAccLimitResolutionRpmS);
  return s;
}

int64_t StrokeToCounts(const StageModel& stage, double stroke_m) {
  return static_cast<int64_t>(
      std::llround(stage.motor.encoder_counts_per_rev * stroke_m / stage.screw.lead_m));
}

double CountsToStroke(const StageModel& stage, int64_t counts) {
  return static_cast<double>(counts) * stage.screw.lead_m / stage.motor.encoder_counts_per_rev;
}

AffineSegments CapAcceleration(const AffineSegments& acceleration, double limit) {
  return ClampSegments(acceleration, limit, Clamp::kAtMost);
}

double CycleHzOf(double move_time_s, double overhead_s, double dwell_s) {
  return 1.0 / (2.0 * (move_time_s + overhead_s + dwell_s));
}

VendorPrediction PredictVendorCycle(const TorqueEnvelope& envelope, double stroke_rad,
                                    const VendorSettings& settings) {
  const double a_cmd = RpmPerSToRadPerS2(settings.acc_limit_rpm_s);
  const double v_cmd = std::min(RpmToRadPerS(settings.vel_limit_rpm), envelope.speed_cap_rad_s());
  const AccelerationProfile up(CapAcceleration(envelope.drive_acceleration(), a_cmd), v_cmd);
  const AccelerationProfile down(CapAcceleration(envelope.brake_acceleration(), a_cmd), v_cmd);

  // Rest-to-rest: accelerate for t*, then brake to rest, covering the
  // stroke. Parametrised by the accelerating time, which stays well
  // conditioned where the speed creeps up to an asymptote.
  const auto excess = [&](double t) {
    const AccelerationProfile::State s = up.AtTime(t);
    return s.angle_rad + down.AtSpeed(s.speed_rad_s).angle_rad - stroke_rad;
  };
  VendorPrediction p;
  double t_switch = 0.0;
  if (up.reaches_top() && excess(up.top().time_s) <= 0.0) {
    t_switch = up.top().time_s;  // reaches the velocity limit: cruise, then brake
    p.cruise_time_s = -excess(t_switch) / up.top_speed();
  } else {
    // excess(0) = -stroke < 0, and at the time the stroke alone is covered it is >= 0.
    const double t_hi = std::min(up.TimeToAngle(stroke_rad),
                                 up.reaches_top() ? up.top().time_s : INFINITY);
    t_switch = SolveBracketed(excess, 0.0, t_hi, 1e-14).value_or(t_hi);
  }
  const double switch_speed = up.AtTime(t_switch).speed_rad_s;
  p.move_time_s = t_switch + down.AtSpeed(switch_speed).time_s + p.cruise_time_s;
  p.commanded_move_time_s = TrapezoidMoveTime(stroke_rad, v_cmd, a_cmd);
  p.peak_speed_rpm = RadPerSToRpm(switch_speed);
  p.envelope_limits_acceleration = MinOver(envelope.drive_acceleration(), switch_speed) < a_cmd;
  p.envelope_limits_braking = MinOver(envelope.brake_acceleration(), switch_speed) < a_cmd;
  const double dwell_s = 1e-3 * settings.dwell_ms;
  const double extra_s = 1e-3 * settings.move_done_delay_ms;
  p.timing = ResolveTiming(settings.timing, kPointTiming);
  if (settings.timing.per_move_overhead_ms) {
    p.overhead_given = true;
    p.per_move_overhead_ms = *settings.timing.per_move_overhead_ms;
    p.predicted_cycle_hz = CycleHzOf(p.move_time_s, 1e-3 * p.per_move_overhead_ms, dwell_s);
    p.predicted_cycle_hz_low = p.predicted_cycle_hz_high = p.predicted_cycle_hz;
  } else {
    // The braking at rest, and the counts per radian of this move.
    const double a_end = std::min(a_cmd, envelope.brake_acceleration().front().At(0.0));
    const double rad_per_count =
        settings.distance_counts > 0 ? stroke_rad / static_cast<double>(settings.distance_counts)
                                     : 0.0;
    const double correction_s = 1e-3 * settings.timing.overhead_correction_ms.value_or(0.0);
    const auto overhead_s = [&](const DriveTimingValues& timing) {
      const double window_rad = timing.in_range_window_counts * rad_per_count;
      const double window_entry_s = a_end > 0.0 ? std::sqrt(2.0 * window_rad / a_end) : 0.0;
      return std::max(0.0, PerMoveOverheadS(p.commanded_move_time_s, p.move_time_s,
                                            window_entry_s, timing, extra_s) +
                               correction_s);
    };
    const double point_s = overhead_s(p.timing);
    p.per_move_overhead_ms = 1e3 * point_s;
    p.predicted_cycle_hz = CycleHzOf(p.move_time_s, point_s, dwell_s);
    p.predicted_cycle_hz_low =
        CycleHzOf(p.move_time_s, overhead_s(ResolveTiming(settings.timing, kSlowTiming)), dwell_s);
    p.predicted_cycle_hz_high =
        CycleHzOf(p.move_time_s, overhead_s(ResolveTiming(settings.timing, kFastTiming)), dwell_s);
  }

  if (p.cruise_time_s > 0.0) {
    p.binding = {Limit::kVelocityLimit, p.peak_speed_rpm,
                 absl::StrCat("cruises at the velocity limit of ", settings.vel_limit_rpm,
                              " rpm for ", p.cruise_time_s * 1e3, " ms per move")};
  } else if (p.envelope_limits_acceleration) {
    p.binding = {Limit::kTorqueEnvelope, p.peak_speed_rpm,
                 "the drive envelope falls below the commanded acceleration; the axis lags the "
                 "command and the move ends late"};
  } else {
    p.binding = {Limit::kAccelerationLimit, p.peak_speed_rpm,
                 "the commanded acceleration limit sets the move time"};
  }
  return p;
}

namespace {

// The settings' own check, then their stroke against the stage's travel.
absl::Status CheckSettingsOnStage(const StageModel& stage, const VendorSettings& settings) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("vendor_settings", settings.Validate(stage.motor)));
  const double stroke_m = CountsToStroke(stage, settings.distance_counts);
  if (stage.travel_m > 0.0 && stroke_m > stage.travel_m) {
    return base::FieldOutOfRange(
        "vendor_settings.distance_counts", settings.distance_counts,
        absl::StrCat("a stroke of ", stroke_m, " m is past the stage travel of ", stage.travel_m,
                     " m"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<VendorPrediction> PredictVendorCycle(const StageModel& stage,
                                                    const EnvelopeOptions& envelope_options,
                                                    const VendorSettings& settings) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(CheckSettingsOnStage(stage, settings));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope envelope,
                           TorqueEnvelope::Create(stage, envelope_options));
  return PredictVendorCycle(
      envelope, CountsToStroke(stage, settings.distance_counts) / stage.MetresPerRadian(),
      settings);
}

absl::StatusOr<VendorPrediction> PredictVendorCycle(const StageModel& stage,
                                                    const TorqueEnvelope& envelope,
                                                    const VendorSettings& settings) {
  SHUTTLE_RETURN_IF_ERROR(CheckSettingsOnStage(stage, settings));
  return PredictVendorCycle(
      envelope, CountsToStroke(stage, settings.distance_counts) / stage.MetresPerRadian(),
      settings);
}

}  // namespace shuttle::planner
