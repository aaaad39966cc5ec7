// Closed-form motion under a speed-dependent acceleration (METHOD.md §6).
//
// On each piece of a piecewise-affine acceleration a(w) = c0 + c1 w the
// speed and angle are exponentials in time, so the motion from rest is known
// exactly: no time stepping. The same table serves braking, which is the
// time reverse of accelerating from rest under the braking envelope.
#pragma once

#include "absl/container/inlined_vector.h"
#include "shuttle/planner/envelope.h"

namespace shuttle::planner {

// Speed gained [rad/s] after `t` [s] on a piece with acceleration `a0`
// [rad/s^2] at its start and slope `c1` [1/s].
double SpeedGain(double a0, double c1, double t);
// Angle [rad] covered in `t` [s] on such a piece from speed `w0` [rad/s].
double AngleGain(double w0, double a0, double c1, double t);
// Time [s] to gain `dw` [rad/s] on such a piece; +inf if never.
double TimeForSpeedGain(double a0, double c1, double dw);

// Motion from rest under dw/dt = a(w) > 0, capped at a top speed (after
// which it cruises). If a(w) falls to zero before the cap, the top speed is
// approached asymptotically and never reached.
class AccelerationProfile {
 public:
  struct State {
    double time_s = 0.0;      // [s] since rest
    double angle_rad = 0.0;   // [rad] since rest
    double speed_rad_s = 0.0; // [rad/s]
  };

  // `acceleration` covers [0, >= cap] contiguously, in [rad/s^2]; `cap` [rad/s] > 0.
  // Requires a(0) > 0.
  AccelerationProfile(const AffineSegments& acceleration, double cap_rad_s);

  // The state `t` [s] after rest.
  State AtTime(double t) const;
  // The time [s] at which the angle reaches `angle` [rad].
  double TimeToAngle(double angle) const;
  // Time [s] and angle [rad] to reach `speed` [rad/s] <= top_speed().
  State AtSpeed(double speed) const;
  // Acceleration [rad/s^2] at `speed`: 0 once the top speed is reached.
  double AccelerationAt(double speed) const;

  // The highest speed [rad/s]: the cap, or the asymptote where a(w) = 0.
  double top_speed() const { return top_speed_; }
  // True when the cap is reached in finite time (then cruise follows).
  bool reaches_top() const { return reaches_top_; }
  // Time [s] and angle [rad] at which the top speed is reached (inf if never).
  const State& top() const { return knots_.back(); }
  // Pieces and their start states, for callers that walk them.
  const AffineSegments& pieces() const { return pieces_; }
  const absl::InlinedVector<State, 13>& knots() const { return knots_; }

 private:
  AffineSegments pieces_;                 // clipped to [0, top]
  absl::InlinedVector<State, 13> knots_;  // state at each piece's start, plus the end
  double top_speed_ = 0.0;
  bool reaches_top_ = true;
};

}  // namespace shuttle::planner
