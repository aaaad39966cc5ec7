// Exact kinematics on affine-acceleration pieces, and the from-rest table.
#include "shuttle/planner/closed_form.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace shuttle::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this |c1 t| the series forms are exact to double precision.
constexpr double kSeriesThreshold = 1e-4;

// expm1(c t) / c, -> t as c -> 0.
double E1(double c, double t) {
  const double x = c * t;
  if (std::fabs(x) < kSeriesThreshold) return t * (1.0 + x / 2.0 + x * x / 6.0 + x * x * x / 24.0);
  return std::expm1(x) / c;
}

// (expm1(c t) / c - t) / c, -> t^2 / 2 as c -> 0.
double E2(double c, double t) {
  const double x = c * t;
  if (std::fabs(x) < kSeriesThreshold) {
    return t * t * (0.5 + x / 6.0 + x * x / 24.0 + x * x * x / 120.0);
  }
  return (std::expm1(x) / c - t) / c;
}

}  // namespace

double SpeedGain(double a0, double c1, double t) { return a0 * E1(c1, t); }

double AngleGain(double w0, double a0, double c1, double t) { return w0 * t + a0 * E2(c1, t); }

double TimeForSpeedGain(double a0, double c1, double dw) {
  if (dw <= 0.0) return 0.0;
  const double y = c1 * dw / a0;  // from w(t) = w0 + a0 expm1(c1 t)/c1
  if (y <= -1.0) return kInf;     // the acceleration reaches zero first
  if (std::fabs(y) < kSeriesThreshold) {
    return dw / a0 * (1.0 - y / 2.0 + y * y / 3.0 - y * y * y / 4.0);
  }
  return std::log1p(y) / c1;
}

AccelerationProfile::AccelerationProfile(const AffineSegments& acceleration, double cap_rad_s) {
  assert(!acceleration.empty() && acceleration.front().At(0.0) > 0.0);
  State state;
  knots_.push_back(state);
  top_speed_ = cap_rad_s;
  for (const AffineSegment& seg : acceleration) {
    if (seg.speed_lo >= cap_rad_s) break;
    AffineSegment piece = seg;
    piece.speed_hi = std::min(seg.speed_hi, cap_rad_s);
    const double a0 = piece.At(piece.speed_lo);
    const double a1 = piece.At(piece.speed_hi);
    if (a0 <= 0.0) {
      // a(w) drops to zero at a knot (a curve that ends with torque left,
      // no floor): the speed reaches the knot in finite time and holds there.
      break;
    }
    const double dt = a1 > 0.0 ? TimeForSpeedGain(a0, piece.c1, piece.speed_hi - piece.speed_lo)
                               : kInf;
    if (!std::isfinite(dt)) {  // a(w) falls to zero at or inside this piece: an asymptote
      if (a1 < 0.0) piece.speed_hi = -piece.c0 / piece.c1;
      pieces_.push_back(piece);
      top_speed_ = piece.speed_hi;
      reaches_top_ = false;
      knots_.push_back({kInf, kInf, top_speed_});
      return;
    }
    state.angle_rad += AngleGain(piece.speed_lo, a0, piece.c1, dt);
    state.time_s += dt;
    state.speed_rad_s = piece.speed_hi;
    pieces_.push_back(piece);
    knots_.push_back(state);
  }
  if (!reaches_top_) knots_.push_back({kInf, kInf, top_speed_});
  else top_speed_ = knots_.back().speed_rad_s;
}

double AccelerationProfile::AccelerationAt(double speed) const {
  if (reaches_top_ && speed >= top_speed_) return 0.0;  // cruising, or holding at a cliff
  for (const AffineSegment& p : pieces_) {
    if (speed <= p.speed_hi) return std::max(p.At(speed), 0.0);
  }
  return 0.0;  // cruising at the cap
}

AccelerationProfile::State AccelerationProfile::AtTime(double t) const {
  for (size_t i = 0; i < pieces_.size(); ++i) {
    if (t < knots_[i + 1].time_s) {
      const AffineSegment& p = pieces_[i];
      const State& k = knots_[i];
      const double dt = t - k.time_s;
      const double a0 = p.At(k.speed_rad_s);
      return {t, k.angle_rad + AngleGain(k.speed_rad_s, a0, p.c1, dt),
              std::min(k.speed_rad_s + SpeedGain(a0, p.c1, dt), p.speed_hi)};
    }
  }
  const State& end = knots_.back();  // cruise at the cap
  return {t, end.angle_rad + end.speed_rad_s * (t - end.time_s), end.speed_rad_s};
}

AccelerationProfile::State AccelerationProfile::AtSpeed(double speed) const {
  for (size_t i = 0; i < pieces_.size(); ++i) {
    const AffineSegment& p = pieces_[i];
    if (speed <= p.speed_hi) {
      const State& k = knots_[i];
      const double a0 = p.At(k.speed_rad_s);
      const double dt = TimeForSpeedGain(a0, p.c1, speed - k.speed_rad_s);
      return {k.time_s + dt, k.angle_rad + AngleGain(k.speed_rad_s, a0, p.c1, dt), speed};
    }
  }
  return knots_.back();
}

double AccelerationProfile::TimeToAngle(double angle) const {
  if (angle <= 0.0) return 0.0;
  for (size_t i = 0; i < pieces_.size(); ++i) {
    if (angle > knots_[i + 1].angle_rad) continue;
    const AffineSegment& p = pieces_[i];
    const State& k = knots_[i];
    const double a0 = p.At(k.speed_rad_s);
    const double target = angle - k.angle_rad;
    // Angle is convex increasing in time on a piece with rising speed, so
    // Newton from a start right of the root converges monotonically: the
    // piece's end, or for an asymptotic piece the time at which its
    // asymptote line w_top t - a0/c1^2 (which the angle stays above) reaches
    // the target.
    double dt = std::isfinite(knots_[i + 1].time_s)
                    ? knots_[i + 1].time_s - k.time_s
                    : (target + a0 / (p.c1 * p.c1)) / p.speed_hi;
    for (int iter = 0; iter < 60; ++iter) {
      const double f = AngleGain(k.speed_rad_s, a0, p.c1, dt) - target;
      const double w = k.speed_rad_s + SpeedGain(a0, p.c1, dt);
      if (!(w > 0.0)) break;
      const double step = f / w;
      dt -= step;
      if (dt < 0.0) dt = 0.0;
      if (std::fabs(step) <= 1e-15 * (k.time_s + dt) + 1e-300) break;
    }
    return k.time_s + dt;
  }
  const State& end = knots_.back();
  return end.time_s + (angle - end.angle_rad) / end.speed_rad_s;
}

}  // namespace shuttle::planner
