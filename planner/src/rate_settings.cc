// Vendor settings for a target rate: the gentlest followable trapezoid whose
// prediction keeps the rate (rate_settings.h).
#include "shuttle/planner/rate_settings.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// The most a gentlest command may ask, as a multiple of the drive's
// acceleration at standstill: past it the axis only lags the command more.
constexpr double kMaxAccelerationOverDrive = 50.0;
// [rpm/s] Below this, whole rpm/s are coarser than the rate tolerance.
constexpr double kSlowAccelerationRpmS = 1000.0;
// Velocity limits tried below the triangle's peak before the refinement.
constexpr int kFollowScanPoints = 128;

// A commanded trapezoid [rad/s], [rad/s^2] and why it was chosen.
struct Command {
  double speed_rad_s = 0.0;
  double accel_rad_s2 = 0.0;
  bool followable = false;
  BindingConstraint binding;
};

// The acceleration [rad/s^2] of the trapezoid at velocity limit `v` [rad/s]
// covering `angle` [rad] in `t` [s] (requires v t > angle).
double AccelerationFor(double angle, double t, double v) { return v * v / (v * t - angle); }

bool Follows(const TorqueEnvelope& env, double v, double a) {
  return a <= FollowableAcceleration(env, v) * (1.0 - kFollowableMargin);
}

// The gentlest command covering `angle` in `t`: see rate_settings.h.
Command GentlestCommand(const TorqueEnvelope& env, double angle, double t) {
  const double cap = env.speed_cap_rad_s();
  const double triangle_peak = 2.0 * angle / t;
  Command c;
  c.speed_rad_s = std::min(triangle_peak, cap);
  c.accel_rad_s2 = AccelerationFor(angle, t, c.speed_rad_s);
  if (Follows(env, c.speed_rad_s, c.accel_rad_s2)) {
    c.followable = true;
    if (triangle_peak >= cap) {
      c.binding = {Limit::kSpeedCap, RadPerSToRpm(cap),
                   "the velocity limit is the motor's speed limit; the acceleration limit is the "
                   "lowest that keeps the rate"};
    } else {
      c.binding = {Limit::kNone, RadPerSToRpm(c.speed_rad_s),
                   "the requested rate: the gentlest move that keeps it (a triangle, the lowest "
                   "acceleration and torque)"};
    }
    return c;
  }
  // Lower limits need more acceleration, and the envelope gives more at low
  // speed: the highest followable limit is the gentlest followable command.
  // The followable limits need not be one interval (a(v) falls with v, and
  // so may the envelope's acceleration): scan, the envelope's knots
  // included, from the top down.
  const double v_floor = angle / t;  // the limit at which a would be infinite
  std::vector<double> limits;
  for (int i = 1; i < kFollowScanPoints; ++i) {
    limits.push_back(c.speed_rad_s - (c.speed_rad_s - v_floor) * i / kFollowScanPoints);
  }
  for (const AffineSegment& s : env.drive_acceleration()) {
    for (const double w : {s.speed_lo, s.speed_hi}) {
      if (w > v_floor && w < c.speed_rad_s) limits.push_back(w);
    }
  }
  std::sort(limits.begin(), limits.end(), std::greater<double>());
  double failing = c.speed_rad_s;
  for (const double v : limits) {
    if (!Follows(env, v, AccelerationFor(angle, t, v))) {
      failing = v;
      continue;
    }
    double ok = v;
    for (int k = 0; k < 40 && failing - ok > 1e-12 * failing; ++k) {
      const double mid = 0.5 * (ok + failing);
      (Follows(env, mid, AccelerationFor(angle, t, mid)) ? ok : failing) = mid;
    }
    Command f;
    f.speed_rad_s = ok;
    f.accel_rad_s2 = AccelerationFor(angle, t, ok);
    f.followable = true;
    f.binding = {Limit::kTorqueEnvelope, RadPerSToRpm(c.speed_rad_s),
                 absl::StrFormat("the gentlest move (a %.0f rpm peak) needs more acceleration "
                                 "than the motor has at speed: a velocity limit of %.0f rpm with "
                                 "a higher acceleration keeps the rate and is followed",
                                 RadPerSToRpm(c.speed_rad_s), RadPerSToRpm(ok))};
    return f;
  }
  c.binding = {Limit::kTorqueEnvelope, RadPerSToRpm(c.speed_rad_s),
               "no followable settings keep this rate: the axis lags the command, and the "
               "prediction includes the lag"};
  return c;
}

}  // namespace

absl::Status RateSettingsRequest::Validate(const StageModel& stage) const {
  SHUTTLE_RETURN_IF_ERROR(ValidateStroke(stage, stroke_m, "stroke_m"));
  SHUTTLE_RETURN_IF_ERROR(ValidateCycleRate(cycle_hz, "cycle_hz"));
  return base::InField("options", options.Validate());
}

absl::StatusOr<RateSettings> PlanSettingsForRate(const StageModel& stage,
                                                 const TorqueEnvelope& envelope,
                                                 const RateSettingsRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  const int64_t counts = StrokeToCounts(stage, request.stroke_m);
  if (counts < 1) {
    return base::InvalidField("stroke_m", request.stroke_m, "less than one encoder count");
  }
  const double angle = CountsToStroke(stage, counts) / stage.MetresPerRadian();  // [rad]
  const double cap = envelope.speed_cap_rad_s();
  // [s] the longest move: the half period less the dwell and extra delay
  // (the drive's own overhead is >= 0).
  const double t_max =
      0.5 / request.cycle_hz - 1e-3 * (request.options.dwell_ms + request.options.move_done_delay_ms);
  // [s] the shortest move worth commanding: its gentlest acceleration at the cap.
  const double a_cap =
      kMaxAccelerationOverDrive * envelope.DriveTorque(0.0) / envelope.inertia_kg_m2();
  double t_min = 2.0 * std::sqrt(angle / a_cap);
  if (2.0 * angle / t_min > cap) t_min = (cap * cap / a_cap + angle) / cap;

  const auto settings_for = [&](double t, Command* command) {
    *command = GentlestCommand(envelope, angle, t);
    // The drive takes whole rpm: round the velocity limit first and give
    // the acceleration that keeps the move time at it, so a slow move's
    // time does not jump with its rpm (followability kept).
    const double whole_rad_s =
        RpmToRadPerS(std::floor(RadPerSToRpm(command->speed_rad_s) * (1.0 + 1e-12)));
    if (whole_rad_s < command->speed_rad_s && whole_rad_s > angle / t * (1.0 + 1e-9)) {
      const double accel = AccelerationFor(angle, t, whole_rad_s);
      if (!command->followable || Follows(envelope, whole_rad_s, accel)) {
        command->speed_rad_s = whole_rad_s;
        command->accel_rad_s2 = accel;
      }
    }
    // A slow move's acceleration is a few whole rpm/s, and rounding it down
    // would slow the move by far more than the tolerance: round it up
    // instead, and take the (whole, rounded up) velocity limit that keeps
    // the move time at it, so the move is at most a whole rpm early and the
    // dwell takes up the rest (below).
    const double accel_rpm_s = RadPerS2ToRpmPerS(command->accel_rad_s2);
    if (accel_rpm_s < kSlowAccelerationRpmS) {
      const double a = RpmPerSToRadPerS2(std::ceil(accel_rpm_s * (1.0 - 1e-12)));
      // The cruising root of t = angle / v + v / a.
      const double disc = a * a * t * t - 4.0 * a * angle;
      if (disc >= 0.0) {
        const double v = RpmToRadPerS(
            std::ceil(RadPerSToRpm(0.5 * (a * t - std::sqrt(disc))) * (1.0 - 1e-12)));
        if (v <= cap && (!command->followable || Follows(envelope, v, a))) {
          command->speed_rad_s = v;
          command->accel_rad_s2 = a;
        }
      }
    }
    VendorSettings s;
    s.distance_counts = counts;
    s.vel_limit_rpm = RadPerSToRpm(command->speed_rad_s);
    s.acc_limit_rpm_s = RadPerS2ToRpmPerS(command->accel_rad_s2);
    s.dwell_ms = request.options.dwell_ms;
    s.move_done_delay_ms = request.options.move_done_delay_ms;
    s.timing = request.options.timing;
    return RoundForDrive(s, stage.motor);
  };
  const auto rate_of = [&](const VendorSettings& s) {
    return PredictVendorCycle(envelope, angle, s).predicted_cycle_hz;
  };
  const auto too_fast = [&](double best_hz) {
    return base::FieldOutOfRange(
        "cycle_hz", absl::StrFormat("%g", request.cycle_hz),
        absl::StrFormat("vendor settings reach at most %.4g Hz at a stroke of %g m (the move, the "
                        "drive's per-move overhead and the dwell of %g ms)",
                        best_hz, request.stroke_m, request.options.dwell_ms));
  };
  if (!(t_max > t_min)) {
    Command c;
    return too_fast(rate_of(settings_for(t_min, &c)));
  }

  // The prediction falls as the commanded move time grows: bisect on it.
  // Followable commands exist from some move time t_f on (a command
  // followed at t is followed, with less acceleration, at any longer
  // time), and there the prediction falls strictly; below t_f the axis
  // lags and the prediction need not be monotone. So the followable range
  // is searched alone whenever it reaches the rate.
  Command command;
  double lo = t_min, hi = t_max;
  settings_for(t_max, &command);
  if (command.followable) {
    double t_lagging = t_min, t_followed = t_max;
    if (settings_for(t_min, &command), command.followable) t_followed = t_min;
    for (int i = 0; i < 60 && t_followed - t_lagging > 1e-12 * t_followed; ++i) {
      const double mid = 0.5 * (t_lagging + t_followed);
      settings_for(mid, &command);
      (command.followable ? t_followed : t_lagging) = mid;
    }
    if (rate_of(settings_for(t_followed, &command)) >= request.cycle_hz * (1.0 - kRateTolerance)) {
      lo = t_followed;
    } else {
      hi = t_followed;
    }
  }
  VendorSettings best = settings_for(lo, &command);
  double best_hz = rate_of(best);
  if (best_hz < request.cycle_hz * (1.0 - kRateTolerance)) return too_fast(best_hz);
  Command best_command = command;
  // The slowest settings still at least as fast as the rate: a dwell can
  // slow them to it where the drive's whole units cannot.
  VendorSettings above = best;
  double above_hz = best_hz;
  Command above_command = command;
  for (int i = 0; i < 80 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    const VendorSettings s = settings_for(mid, &command);
    const double hz = rate_of(s);
    if (std::abs(hz / request.cycle_hz - 1.0) < std::abs(best_hz / request.cycle_hz - 1.0)) {
      best = s;
      best_hz = hz;
      best_command = command;
    }
    if (hz >= request.cycle_hz && hz < above_hz) {
      above = s;
      above_hz = hz;
      above_command = command;
    }
    (hz > request.cycle_hz ? lo : hi) = mid;
    if (std::abs(hz / request.cycle_hz - 1.0) < 1e-5) break;
  }
  if (std::abs(best_hz / request.cycle_hz - 1.0) > 0.5 * kRateTolerance &&
      above_hz >= request.cycle_hz) {
    // Slow moves step in whole rpm and rpm/s by more than the tolerance:
    // take the slowest that is fast enough and lengthen its dwell (whole ms,
    // as the drive takes it) by the time it is early.
    const double early_ms = 1e3 * (0.5 / request.cycle_hz - 0.5 / above_hz);
    if (above.dwell_ms + std::round(early_ms) > kMaxDelayMs) {
      return base::FieldOutOfRange(
          "cycle_hz", absl::StrFormat("%g", request.cycle_hz),
          absl::StrFormat("slower than the drive's whole rpm and rpm/s can command at a stroke of "
                          "%g m, even with the longest dwell (%g ms)",
                          request.stroke_m, kMaxDelayMs));
    }
    above.dwell_ms += std::round(early_ms);
    best = above;
    best_hz = rate_of(above);
    best_command = above_command;
    best_command.binding.detail += absl::StrFormat(
        "; the dwell is %g ms longer than asked: whole rpm and rpm/s cannot command a move this "
        "slow to the rate",
        std::round(early_ms));
  }
  RateSettings out;
  out.settings = best;
  out.prediction = PredictVendorCycle(envelope, angle, best);
  out.rate_error = out.prediction.predicted_cycle_hz / request.cycle_hz - 1.0;
  if (out.rate_error > kRateTolerance) {
    // Whole rpm/s cannot command a move this slow (the gentlest is faster).
    return base::FieldOutOfRange(
        "cycle_hz", absl::StrFormat("%g", request.cycle_hz),
        absl::StrFormat("slower than the gentlest settings the drive takes (whole rpm and rpm/s) "
                        "give at a stroke of %g m, %.4g Hz; add dwell to slow them",
                        request.stroke_m, best_hz));
  }
  if (out.rate_error < -kRateTolerance) return too_fast(best_hz);
  out.followable = CheckFollowable(envelope, best).followable;
  out.binding = best_command.binding;
  return out;
}

}  // namespace shuttle::planner
