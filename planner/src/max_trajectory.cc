// The max trajectory: paper stepping and closed form, and its full-cycle samples.
#include "shuttle/planner/max_trajectory.h"

#include <algorithm>
#include <cmath>

#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Drive angular acceleration at `speed` [rad/s^2], zero at the cap.
double DriveAcceleration(const TorqueEnvelope& env, double speed) {
  if (speed >= env.speed_cap_rad_s()) return 0.0;
  return env.DriveTorque(speed) / env.inertia_kg_m2();
}

// Accelerating-quarter state at one sample: angle, speed, acceleration.
struct QuarterSample {
  double angle_rad, speed_rad_s, accel_rad_s2;
};

// Writes sample k of a mirrored cycle from the quarter sample at the
// mirrored index, given the quarter's end angle.
void WriteMirrored(const TorqueEnvelope& env, double metres_per_rad, double quarter_angle,
                   int k, int nodes, double period, const QuarterSample& q, bool first_quarter,
                   bool outward, SampledTrajectory& out) {
  // Outward: first quarter as is, second quarter mirrored in time and space.
  double angle = first_quarter ? q.angle_rad : 2.0 * quarter_angle - q.angle_rad;
  double speed = q.speed_rad_s;
  double accel = first_quarter ? q.accel_rad_s2 : -q.accel_rad_s2;
  if (!outward) {  // the return stroke mirrors the outward one: x(t) = x(T - t)
    speed = -speed;
  }
  out.time_s[k] = period * static_cast<double>(k) / nodes;
  out.position_m[k] = angle * metres_per_rad;
  out.velocity_m_s[k] = speed * metres_per_rad;
  out.acceleration_m_s2[k] = accel * metres_per_rad;
  out.net_torque_n_m[k] = accel * env.inertia_kg_m2();
  out.motor_torque_n_m[k] = out.net_torque_n_m[k] + env.FrictionTorque(speed);
  out.speed_rpm[k] = RadPerSToRpm(speed);
}

}  // namespace

namespace {

// The paper's stepping; with `kSlope`, also the derivative of every state
// with respect to the quarter period (dt = Q / steps, so d dt / dQ =
// 1 / steps), in variables of its own: the state's arithmetic is the same
// with and without it.
template <bool kSlope>
PaperQuarterSlope StepQuarter(const TorqueEnvelope& envelope, double quarter_period_s, int steps,
                              PaperSteps* trace) {
  const double dt = quarter_period_s / steps;
  const double ddt = 1.0 / steps;
  const double cap = envelope.speed_cap_rad_s();
  const double inertia = envelope.inertia_kg_m2();
  const double floor = envelope.torque_floor_n_m();
  if (trace != nullptr) {
    trace->angle_rad.resize(steps + 1);
    trace->speed_rad_s.resize(steps + 1);
    trace->accel_rad_s2.resize(steps + 1);
  }
  PaperQuarterSlope out;
  QuarterResult& r = out.quarter;
  double w = 0.0;
  double dw = 0.0, dangle = 0.0;  // d/dQ
  size_t piece = 0;
  for (int j = 0; j < steps; ++j) {
    // a = DriveAcceleration(w): max(T_m - tau_c - b w, floor) / I, 0 at the cap.
    double a = 0.0, da_dw = 0.0;
    if (w < cap) {
      const TorqueEnvelope::RawDrive raw = envelope.RawDriveAt(w, piece);
      const bool on_floor = raw.torque_n_m < floor;
      r.leans_on_floor |= on_floor;
      a = std::max(raw.torque_n_m, floor) / inertia;
      if constexpr (kSlope) da_dw = on_floor ? 0.0 : raw.slope_n_m_s_per_rad / inertia;
    }
    const double free_w = w + a * dt;
    const double w_next = std::min(free_w, cap);
    if (trace != nullptr) {
      trace->angle_rad[j] = r.angle_rad;
      trace->speed_rad_s[j] = w;
      trace->accel_rad_s2[j] = a;
    }
    if constexpr (kSlope) {
      const double dw_next = free_w < cap ? dw + da_dw * dw * dt + a * ddt : 0.0;
      dangle += dw * dt + w * ddt + 0.5 * ((dw_next - dw) * dt + (w_next - w) * ddt);
      dw = dw_next;
    }
    r.angle_rad += w * dt + 0.5 * (w_next - w) * dt;
    w = w_next;
  }
  out.angle_per_quarter_period = dangle;
  if (trace != nullptr) {
    trace->angle_rad[steps] = r.angle_rad;
    trace->speed_rad_s[steps] = w;
    trace->accel_rad_s2[steps] = DriveAcceleration(envelope, w);
  }
  r.peak_speed_rad_s = w;
  r.reaches_speed_cap = w >= cap;
  return out;
}

}  // namespace

QuarterResult PaperQuarter(const TorqueEnvelope& envelope, double quarter_period_s, int steps,
                           PaperSteps* trace) {
  return StepQuarter<false>(envelope, quarter_period_s, steps, trace).quarter;
}

PaperQuarterSlope PaperQuarterWithSlope(const TorqueEnvelope& envelope, double quarter_period_s,
                                        int steps) {
  return StepQuarter<true>(envelope, quarter_period_s, steps, nullptr);
}

QuarterResult ExactQuarter(const TorqueEnvelope& envelope, const AccelerationProfile& profile,
                           double quarter_period_s) {
  const AccelerationProfile::State s = profile.AtTime(quarter_period_s);
  QuarterResult r;
  r.angle_rad = s.angle_rad;
  r.peak_speed_rad_s = s.speed_rad_s;
  r.reaches_speed_cap = profile.reaches_top() && quarter_period_s >= profile.top().time_s;
  r.leans_on_floor = s.speed_rad_s > envelope.floor_from_rad_s();
  return r;
}

QuarterResult SampleMaxTrajectory(const TorqueEnvelope& envelope, double metres_per_rad,
                                  double cycle_hz, const PlannerOptions& options,
                                  SampledTrajectory& out) {
  const int nodes = options.nodes;
  const double period = 1.0 / cycle_hz;
  out.Resize(nodes + 1);

  if (options.mode == PlannerMode::kPaper) {
    // The quarter's own steps are the samples: N/4 steps of T/N.
    const int steps = nodes / 4;
    PaperSteps trace;
    const QuarterResult result = PaperQuarter(envelope, 0.25 * period, steps, &trace);
    for (int k = 0; k <= nodes; ++k) {
      const bool outward = 2 * k <= nodes;
      const int k_out = outward ? k : nodes - k;  // index on the outward stroke
      const bool first_quarter = k_out <= steps;
      const int j = first_quarter ? k_out : 2 * steps - k_out;
      WriteMirrored(envelope, metres_per_rad, result.angle_rad, k, nodes, period,
                    {trace.angle_rad[j], trace.speed_rad_s[j], trace.accel_rad_s2[j]},
                    first_quarter, outward, out);
    }
    return result;
  }

  const AccelerationProfile profile(envelope.drive_acceleration(), envelope.speed_cap_rad_s());
  const double quarter = 0.25 * period;
  const QuarterResult result = ExactQuarter(envelope, profile, quarter);
  for (int k = 0; k <= nodes; ++k) {
    const double t = period * static_cast<double>(k) / nodes;
    const bool outward = t <= 0.5 * period;
    const double t_out = outward ? t : period - t;
    const bool first_quarter = t_out <= quarter;
    const double t_acc = first_quarter ? t_out : 0.5 * period - t_out;
    const AccelerationProfile::State s = profile.AtTime(t_acc);
    const double accel = profile.AccelerationAt(s.speed_rad_s);
    WriteMirrored(envelope, metres_per_rad, result.angle_rad, k, nodes, period,
                  {s.angle_rad, s.speed_rad_s, accel}, first_quarter, outward, out);
  }
  return result;
}

}  // namespace shuttle::planner
