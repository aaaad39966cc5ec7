// Followable vendor settings: the best (velocity, acceleration) limits that
// the torque envelope can follow, and the check of given settings.
#include "shuttle/planner/feasible_settings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Points of the 1-D scan over the velocity limit before the local refinement.
constexpr int kScanPoints = 512;

// Duration [s] of a rest-to-rest trapezoid over `angle` [rad] at the given
// limits [rad/s], [rad/s^2]: a triangle when the velocity limit is not reached.
double TrapezoidMoveTime(double angle, double v_max, double a_max) {
  if (!(a_max > 0.0)) return std::numeric_limits<double>::infinity();
  if (angle * a_max >= v_max * v_max) return angle / v_max + v_max / a_max;
  return 2.0 * std::sqrt(angle / a_max);
}

// The minimum of `segments` over [0, speed] and the speed where it is taken;
// at a knot exactly, only the piece left of it counts.
struct Lowest {
  double value;
  double at_speed;
};
Lowest LowestOver(const AffineSegments& segments, double speed) {
  Lowest low{segments.front().At(0.0), 0.0};
  for (size_t i = 0; i < segments.size(); ++i) {
    const AffineSegment& s = segments[i];
    if (i > 0 && s.speed_lo >= speed) break;
    const double hi = std::min(s.speed_hi, speed);
    for (const double w : {s.speed_lo, hi}) {
      if (s.At(w) < low.value) low = {s.At(w), w};
    }
  }
  return low;
}

// A speed range [rad/s].
struct Range {
  double lo, hi;
};

// Speed ranges within [0, limit] where `segments` fall below `value`, merged
// where they touch, in increasing order.
std::vector<Range> RangesBelow(const AffineSegments& segments, double limit, double value) {
  std::vector<Range> out;
  for (size_t i = 0; i < segments.size(); ++i) {
    const AffineSegment& s = segments[i];
    if (i > 0 && s.speed_lo >= limit) break;  // at a knot exactly, the piece left of it counts
    const double lo = s.speed_lo;
    const double hi = std::min(s.speed_hi, limit);
    const bool lo_fails = s.At(lo) < value;
    const bool hi_fails = s.At(hi) < value;
    if (!lo_fails && !hi_fails) continue;
    Range r{lo, hi};
    if (lo_fails != hi_fails) {  // an affine piece crossing the value: split at the crossing
      const double cross = std::clamp((value - s.c0) / s.c1, lo, hi);
      (lo_fails ? r.hi : r.lo) = cross;
    }
    if (!out.empty() && r.lo <= out.back().hi * (1.0 + 1e-12)) {
      out.back().hi = std::max(out.back().hi, r.hi);
    } else {
      out.push_back(r);
    }
  }
  return out;
}

// Minimises f over [lo, hi] by golden-section search (f unimodal there).
template <typename F>
double GoldenMinimum(F f, double lo, double hi) {
  constexpr double kInvPhi = 0.6180339887498949;
  double a = lo, b = hi;
  double x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 120 && b - a > 1e-15 * b; ++i) {
    if (f1 <= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kInvPhi * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kInvPhi * (b - a);
      f2 = f(x2);
    }
  }
  return f1 <= f2 ? x1 : x2;
}

// The velocity limit [rad/s] that minimises the followable trapezoid's move
// time over `angle` [rad].
double BestVelocityLimit(const TorqueEnvelope& env, double angle) {
  const double cap = env.speed_cap_rad_s();
  const auto a_of = [&env](double v) { return FollowableAcceleration(env, v); };
  // Past the speed v_b where v^2 = angle a(v) the move is a triangle that
  // never reaches v, and a(v) only falls with v: the best v is at most v_b.
  // v^2 - angle a(v) rises strictly with v, so bisection finds v_b.
  double v_b = cap;
  if (cap * cap > angle * a_of(cap)) {
    double lo = 0.0, hi = cap;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (mid * mid > angle * a_of(mid) ? hi : lo) = mid;
    }
    v_b = lo;
  }
  const auto time_of = [&](double v) { return TrapezoidMoveTime(angle, v, a_of(v)); };
  // Scan, with the envelope's knots (where a(v) may turn or jump), then
  // refine between the best candidate's neighbours.
  std::vector<double> candidates;
  for (int i = 1; i <= kScanPoints; ++i) candidates.push_back(v_b * i / kScanPoints);
  for (const AffineSegment& s : env.drive_acceleration()) {
    for (const double w : {s.speed_lo, s.speed_hi}) {
      if (w > 0.0 && w < v_b) candidates.push_back(w);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  size_t best = 0;
  double best_time = time_of(candidates[0]);
  for (size_t i = 1; i < candidates.size(); ++i) {
    const double t = time_of(candidates[i]);
    if (t < best_time) {
      best = i;
      best_time = t;
    }
  }
  const double lo = best == 0 ? 0.5 * candidates[0] : candidates[best - 1];
  const double hi = best + 1 < candidates.size() ? candidates[best + 1] : candidates[best];
  const double refined = GoldenMinimum(time_of, lo, hi);
  return time_of(refined) < best_time ? refined : candidates[best];
}

}  // namespace

double FollowableAcceleration(const TorqueEnvelope& envelope, double speed_rad_s) {
  // Clipped at zero: a piece that ends at zero may round a hair below it.
  return std::max(LowestOver(envelope.drive_acceleration(), speed_rad_s).value, 0.0);
}

absl::Status FeasibleSettingsRequest::Validate(const StageModel& stage) const {
  SHUTTLE_RETURN_IF_ERROR(ValidateStroke(stage, stroke_m, "stroke_m"));
  return base::InField("options", options.Validate());
}

absl::StatusOr<FeasibleSettings> PlanFeasibleSettings(const StageModel& stage,
                                                      const FeasibleSettingsRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, request.options.planner.envelope));
  return PlanFeasibleSettings(stage, env, request);
}

absl::StatusOr<FeasibleSettings> PlanFeasibleSettings(const StageModel& stage,
                                                      const TorqueEnvelope& env,
                                                      const FeasibleSettingsRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  FeasibleSettings out;
  VendorSettings& vs = out.settings;
  vs.distance_counts = StrokeToCounts(stage, request.stroke_m);
  if (vs.distance_counts < 1) {
    return base::InvalidField("stroke_m", request.stroke_m, "shorter than one encoder count");
  }
  const double angle = CountsToStroke(stage, vs.distance_counts) / stage.MetresPerRadian();
  const double v_best = BestVelocityLimit(env, angle);
  const Lowest lowest = LowestOver(env.drive_acceleration(), v_best);
  vs.vel_limit_rpm = std::min(RadPerSToRpm(v_best), stage.motor.max_speed_rpm);
  vs.acc_limit_rpm_s = RadPerS2ToRpmPerS(lowest.value * (1.0 - kFollowableMargin));
  vs.dwell_ms = request.options.dwell_ms;
  vs.move_done_delay_ms = request.options.move_done_delay_ms;
  vs.timing = request.options.timing;
  // As the drive takes them; down keeps them followable.
  if (request.round_for_drive) vs = RoundForDrive(vs, stage.motor);
  SHUTTLE_RETURN_IF_ERROR(base::InField("settings", vs.Validate(stage.motor)));

  const double v_cmd = std::min(RpmToRadPerS(vs.vel_limit_rpm), env.speed_cap_rad_s());
  const double a_cmd = RpmPerSToRadPerS2(vs.acc_limit_rpm_s);
  const double overhead_s = 1e-3 * (vs.dwell_ms + vs.move_done_delay_ms);
  out.move_time_s = TrapezoidMoveTime(angle, v_cmd, a_cmd);
  out.cycle_hz = 1.0 / (2.0 * (out.move_time_s + overhead_s));
  out.cruises = angle * a_cmd >= v_cmd * v_cmd;
  out.peak_speed_rpm = RadPerSToRpm(out.cruises ? v_cmd : std::sqrt(angle * a_cmd));
  const TimeOptimalMove optimal = SolveTimeOptimalMove(env, angle);
  out.time_optimal_cycle_hz = 1.0 / (2.0 * (optimal.move_time_s + overhead_s));
  out.shortfall = 1.0 - out.cycle_hz / out.time_optimal_cycle_hz;
  out.prediction = PredictVendorCycle(env, angle, vs);

  const double at_rpm = RadPerSToRpm(lowest.at_speed);
  if (v_cmd >= env.speed_cap_rad_s() * (1.0 - 1e-12) && out.cruises) {
    out.binding = {Limit::kSpeedCap, vs.vel_limit_rpm,
                   absl::StrFormat("the velocity limit is the motor's speed limit; the "
                                   "acceleration limit is the envelope's minimum, at %.1f rpm",
                                   at_rpm)};
  } else if (env.FloorActive(lowest.at_speed)) {
    out.binding = {Limit::kTorqueFloor, at_rpm,
                   "the acceleration limit is the model's torque floor over I_eff at the "
                   "velocity limit"};
  } else {
    out.binding = {Limit::kTorqueEnvelope, at_rpm,
                   absl::StrFormat("the acceleration limit is the drive envelope at %.1f rpm; a "
                                   "higher velocity limit would force a lower one",
                                   at_rpm)};
  }
  return out;
}

Followability CheckFollowable(const TorqueEnvelope& envelope, const VendorSettings& settings) {
  const double v = std::min(RpmToRadPerS(settings.vel_limit_rpm), envelope.speed_cap_rad_s());
  const double a_cmd = RpmPerSToRadPerS2(settings.acc_limit_rpm_s);
  Followability f;
  f.acceleration_margin_rpm_s =
      RadPerS2ToRpmPerS(LowestOver(envelope.drive_acceleration(), v).value - a_cmd);
  const std::vector<Range> drive = RangesBelow(envelope.drive_acceleration(), v, a_cmd);
  const std::vector<Range> brake = RangesBelow(envelope.brake_acceleration(), v, a_cmd);
  f.followable = drive.empty();
  if (!brake.empty()) {
    f.braking_fails = true;
    f.first_braking_failure_rpm = RadPerSToRpm(brake.front().lo);
  }
  if (f.followable) {
    f.binding = {Limit::kNone, 0.0,
                 "the commanded acceleration is within the envelope up to the velocity limit"};
    return f;
  }
  // A failure from standstill is located by a root a rounding error off 0.
  const double lo = drive.front().lo <= 1e-9 * std::max(v, 1.0) ? 0.0 : drive.front().lo;
  f.first_failing_speed_rpm = RadPerSToRpm(lo);
  f.failing_until_rpm = RadPerSToRpm(drive.front().hi);
  // Just right of the failure's start, where the envelope is below a_cmd.
  const double probe = std::nextafter(drive.front().lo, v + 1.0);
  const bool floor = envelope.FloorActive(std::min(probe, v));
  f.binding = {floor ? Limit::kTorqueFloor : Limit::kTorqueEnvelope, f.first_failing_speed_rpm,
               absl::StrFormat("the commanded %.6g rpm/s exceeds the %s from %.1f to %.1f rpm; "
                               "the axis lags the command there",
                               settings.acc_limit_rpm_s,
                               floor ? "torque floor over I_eff" : "drive envelope",
                               f.first_failing_speed_rpm, f.failing_until_rpm)};
  return f;
}

absl::StatusOr<Followability> CheckFollowable(const StageModel& stage,
                                              const EnvelopeOptions& envelope_options,
                                              const VendorSettings& settings) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(base::InField("vendor_settings", settings.Validate(stage.motor)));
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope envelope,
                           TorqueEnvelope::Create(stage, envelope_options));
  return CheckFollowable(envelope, settings);
}

}  // namespace shuttle::planner
