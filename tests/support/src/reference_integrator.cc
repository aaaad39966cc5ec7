// Classical RK4 on dw/dt = a(w), dtheta/dt = w, with a speed cap.
#include "shuttle/testing/reference_integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/functional/function_ref.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// One RK4 step of (theta, w) under a(w), with w capped at `cap`.
ReferenceState Rk4Step(absl::FunctionRef<double(double)> accel, double cap, ReferenceState s,
                       double dt) {
  const auto a = [&](double w) { return w >= cap ? 0.0 : accel(std::min(w, cap)); };
  const double k1w = a(s.speed_rad_s), k1t = s.speed_rad_s;
  const double k2w = a(s.speed_rad_s + 0.5 * dt * k1w), k2t = s.speed_rad_s + 0.5 * dt * k1w;
  const double k3w = a(s.speed_rad_s + 0.5 * dt * k2w), k3t = s.speed_rad_s + 0.5 * dt * k2w;
  const double k4w = a(s.speed_rad_s + dt * k3w), k4t = s.speed_rad_s + dt * k3w;
  s.angle_rad += dt / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
  s.speed_rad_s = std::min(s.speed_rad_s + dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w), cap);
  return s;
}

// Advances `s` by `duration` [s] under the piecewise-affine acceleration
// `pieces` capped at `cap`: each piece's own affine law is integrated by RK4
// and, where a step would cross the piece's end (where the acceleration may
// jump: a curve's end, the floor, a commanded limit), the crossing is located
// by bisection and the step goes on with the next piece, so RK4 keeps its
// order across the jump. `piece` carries the current piece between calls.
ReferenceState AdvancePiecewise(const AffineSegments& pieces, double cap, ReferenceState s,
                                double duration, size_t& piece) {
  double left = duration;
  while (left > 0.0) {
    while (piece + 1 < pieces.size() && s.speed_rad_s >= pieces[piece].speed_hi) ++piece;
    const AffineSegment& p = pieces[piece];
    const auto accel = [&p](double w) { return std::max(p.At(w), 0.0); };
    const double end = std::min(p.speed_hi, cap);
    // The piece's own law, continued past its end (no cap inside the step):
    // the crossing of `end`, the cap included, is located below.
    constexpr double kNoCap = std::numeric_limits<double>::infinity();
    const ReferenceState next = Rk4Step(accel, kNoCap, s, left);
    if (next.speed_rad_s < end || (end < cap && piece + 1 == pieces.size())) return next;
    double lo = 0.0, hi = left;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (Rk4Step(accel, kNoCap, s, mid).speed_rad_s < end ? lo : hi) = mid;
    }
    s = Rk4Step(accel, kNoCap, s, hi);
    s.speed_rad_s = end;
    left -= hi;
    if (end >= cap) {  // at the cap: cruise out the rest of the step
      s.angle_rad += cap * left;
      return s;
    }
  }
  return s;
}

}  // namespace

ReferenceState ReferenceFromRest(const TorqueEnvelope& envelope, double duration_s, int steps) {
  const double dt = duration_s / steps;
  ReferenceState s;
  size_t piece = 0;
  for (int i = 0; i < steps; ++i) {
    s = AdvancePiecewise(envelope.drive_acceleration(), envelope.speed_cap_rad_s(), s, dt, piece);
  }
  return s;
}

double ReferenceMaxRate(const TorqueEnvelope& envelope, double stroke_rad, double dt_s) {
  const auto drive = [&](double w) { return envelope.DriveTorque(w) / envelope.inertia_kg_m2(); };
  const double half = 0.5 * stroke_rad;
  ReferenceState s;
  double t = 0.0;
  while (true) {
    const ReferenceState next = Rk4Step(drive, envelope.speed_cap_rad_s(), s, dt_s);
    if (next.angle_rad >= half) {
      // Cubic Hermite on the step for the crossing time.
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 60; ++i) {
        const double u = 0.5 * (lo + hi);
        const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
        const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
        const double angle = h00 * s.angle_rad + h10 * dt_s * s.speed_rad_s +
                             h01 * next.angle_rad + h11 * dt_s * next.speed_rad_s;
        (angle < half ? lo : hi) = u;
      }
      return 0.25 / (t + 0.5 * (lo + hi) * dt_s);
    }
    s = next;
    t += dt_s;
  }
}

double ReferenceVendorMoveTime(const TorqueEnvelope& envelope, double stroke_rad,
                               const VendorSettings& settings, double dt_s) {
  const double a_cmd = RpmPerSToRadPerS2(settings.acc_limit_rpm_s);
  const double v_cmd = std::min(RpmToRadPerS(settings.vel_limit_rpm), envelope.speed_cap_rad_s());
  const AffineSegments up = CapAcceleration(envelope.drive_acceleration(), a_cmd);
  const AffineSegments down = CapAcceleration(envelope.brake_acceleration(), a_cmd);

  // Braking, time-reversed: from rest up to v_cmd; (angle, speed) per step.
  std::vector<ReferenceState> braking{{0.0, 0.0}};
  size_t piece = 0;
  while (braking.back().speed_rad_s < v_cmd && braking.size() < 20'000'000) {
    braking.push_back(AdvancePiecewise(down, v_cmd, braking.back(), dt_s, piece));
  }
  // Stopping distance [rad] and time [s] from speed w: the table's step
  // below w, then a partial step located by bisection.
  const auto stop_at = [&](double w, double* time_s) {
    auto it = std::lower_bound(braking.begin(), braking.end(), w,
                               [](const ReferenceState& s, double v) { return s.speed_rad_s < v; });
    if (it == braking.begin()) {
      *time_s = 0.0;
      return 0.0;
    }
    const auto prev = std::prev(it);
    double lo = 0.0, hi = dt_s;
    ReferenceState at = *prev;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      size_t p = 0;
      at = AdvancePiecewise(down, v_cmd, *prev, mid, p);
      (at.speed_rad_s < w ? lo : hi) = mid;
    }
    *time_s = static_cast<double>(prev - braking.begin()) * dt_s + 0.5 * (lo + hi);
    return at.angle_rad;
  };
  // Distance [rad] still to go once braking from state s would stop.
  const auto gap_of = [&](const ReferenceState& st, double* stop_time) {
    return stroke_rad - st.angle_rad - stop_at(st.speed_rad_s, stop_time);
  };

  // Step forward, scanning with a cheap bound (the stopping distance of the
  // table entry below the speed, never more than the true one) until the
  // switch to braking has surely passed or the velocity limit is reached.
  std::vector<ReferenceState> forward{{0.0, 0.0}};
  std::vector<size_t> forward_piece{0};
  const auto cheap_gap = [&](const ReferenceState& st) {
    auto it = std::lower_bound(braking.begin(), braking.end(), st.speed_rad_s,
                               [](const ReferenceState& b, double v) { return b.speed_rad_s < v; });
    const double lower = it == braking.begin() ? 0.0 : std::prev(it)->angle_rad;
    return stroke_rad - st.angle_rad - lower;
  };
  piece = 0;
  while (forward.size() < 100'000'000) {
    const ReferenceState next = AdvancePiecewise(up, v_cmd, forward.back(), dt_s, piece);
    forward.push_back(next);
    forward_piece.push_back(piece);
    if (cheap_gap(next) <= 0.0) break;
    if (next.speed_rad_s >= v_cmd) {
      double stop_time = 0.0;
      const double gap = gap_of(next, &stop_time);
      if (gap > 0.0) {  // cruise, then brake from the limit
        return static_cast<double>(forward.size() - 1) * dt_s + gap / v_cmd + stop_time;
      }
      break;
    }
  }
  // The first step whose precise gap is <= 0 (the gap falls monotonically).
  size_t lo_k = 0, hi_k = forward.size() - 1;
  double stop_time = 0.0;
  while (hi_k - lo_k > 1) {
    const size_t mid = (lo_k + hi_k) / 2;
    (gap_of(forward[mid], &stop_time) > 0.0 ? lo_k : hi_k) = mid;
  }
  // Locate the switch within step lo_k -> hi_k by bisection.
  double lo = 0.0, hi = dt_s;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    size_t p = forward_piece[lo_k];
    (gap_of(AdvancePiecewise(up, v_cmd, forward[lo_k], mid, p), &stop_time) > 0.0 ? lo : hi) =
        mid;
  }
  return static_cast<double>(lo_k) * dt_s + 0.5 * (lo + hi) + stop_time;
}


// Position [rad] of a rest-to-rest trapezoid from 0 to `distance` at `t_s`.
double TrapezoidAngleAt(double distance, double v, double a, double t_s) {
  const double ramp = distance * a >= v * v ? v / a : std::sqrt(distance / a);
  const double peak = a * ramp;
  const double cruise = distance * a >= v * v ? distance / v - ramp : 0.0;
  const double total = 2.0 * ramp + cruise;
  if (t_s <= 0.0) return 0.0;
  if (t_s >= total) return distance;
  if (t_s < ramp) return 0.5 * a * t_s * t_s;
  if (t_s < ramp + cruise) return 0.5 * a * ramp * ramp + peak * (t_s - ramp);
  const double left = total - t_s;
  return distance - 0.5 * a * left * left;
}

double ReferenceVendorOverhead(const TorqueEnvelope& envelope, double stroke_rad,
                               const VendorSettings& settings, const DriveTimingValues& timing,
                               double dt_s) {
  const double a_cmd = RpmPerSToRadPerS2(settings.acc_limit_rpm_s);
  const double v_cmd = std::min(RpmToRadPerS(settings.vel_limit_rpm), envelope.speed_cap_rad_s());
  const double tracked_s = ReferenceVendorMoveTime(envelope, stroke_rad, settings, dt_s);
  const double ras_s = 1e-3 * timing.ras_delay_ms;
  const double window_rad =
      timing.in_range_window_counts * stroke_rad / static_cast<double>(settings.distance_counts);

  // The lagging axis's final approach, time-reversed: braking from rest, in
  // fixed steps, until it has covered more than the window.
  const AffineSegments down = CapAcceleration(envelope.brake_acceleration(), a_cmd);
  std::vector<double> approach_rad{0.0};  // angle covered k steps before arrival
  ReferenceState back{0.0, 0.0};
  size_t piece = 0;
  while (back.angle_rad <= window_rad && approach_rad.size() < 10'000'000) {
    back = AdvancePiecewise(down, v_cmd, back, dt_s, piece);
    approach_rad.push_back(back.angle_rad);
  }
  const double lag_arrival_s = tracked_s + 0.5 * ras_s;
  // The lagging axis's distance to go [rad] at time t (its path near the
  // end only: it is farther than the window before that).
  const auto lag_to_go = [&](double t) {
    const double before = lag_arrival_s - t;
    if (before <= 0.0) return 0.0;
    const double k = before / dt_s;
    const size_t i = static_cast<size_t>(k);
    if (i + 1 >= approach_rad.size()) return approach_rad.back() + 1.0;  // far
    const double f = k - static_cast<double>(i);
    return approach_rad[i] + f * (approach_rad[i + 1] - approach_rad[i]);
  };
  // The smoothed command's distance to go: the moving average of the
  // trapezoid over [t - r, t], by the midpoint rule on 256 points.
  const auto command_to_go = [&](double t) {
    if (ras_s <= 0.0) return stroke_rad - TrapezoidAngleAt(stroke_rad, v_cmd, a_cmd, t);
    double sum = 0.0;
    constexpr int kPoints = 1024;  // the average ends within r / 2048 of its true end
    for (int j = 0; j < kPoints; ++j) {
      sum += TrapezoidAngleAt(stroke_rad, v_cmd, a_cmd, t - ras_s * (j + 0.5) / kPoints);
    }
    return stroke_rad - sum / kPoints;
  };
  const double commanded_s = [&] {
    const double d = stroke_rad;
    return d * a_cmd >= v_cmd * v_cmd ? d / v_cmd + v_cmd / a_cmd : 2.0 * std::sqrt(d / a_cmd);
  }();
  // Step in time: the command has ended once its numerical average has
  // reached the target; the axis is as far as the farther of the two; the
  // timer runs once the command has ended, the axis is in the window, and
  // the tracked move has arrived (the model's floor). Stepping starts 0.5 ms
  // before the command's end the model predicts, so that the average's own
  // end is found, not assumed.
  double t = 0.0;
  const double eps_rad = 1e-12 * stroke_rad;
  const int64_t first =
      std::max<int64_t>(0, static_cast<int64_t>((commanded_s + ras_s - 5e-4) / dt_s));
  for (int64_t k = first; k < first + 1'000'000'000; ++k) {
    t = static_cast<double>(k) * dt_s;
    const bool ended = command_to_go(t) <= eps_rad;
    if (ended && t >= tracked_s && lag_to_go(t) <= window_rad) break;
  }
  return t + 1e-3 * timing.move_done_verify_ms + 1e-3 * settings.move_done_delay_ms - tracked_s;
}

}  // namespace shuttle::planner
