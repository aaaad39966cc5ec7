// One sampled cycle of vendor settings as the axis runs them (vendor_cycle.h).
#include "shuttle/planner/vendor_cycle.h"

#include <algorithm>
#include <cmath>

#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

struct MoveState {
  double angle_rad = 0.0;
  double speed_rad_s = 0.0;
  double accel_rad_s2 = 0.0;
};

// Samples of one move for the following error.
constexpr int kFollowingSamples = 500;

// The commanded trapezoid's angle [rad] at `t` [s] over `angle` at `v`, `a`.
double CommandedAngle(double angle, double v, double a, double t) {
  const double t_ramp = std::min(v / a, std::sqrt(angle / a));
  const double v_top = a * t_ramp;
  const double ramp_angle = 0.5 * a * t_ramp * t_ramp;
  const double t_cruise = std::max(0.0, (angle - 2.0 * ramp_angle) / v_top);
  if (t <= t_ramp) return 0.5 * a * t * t;
  if (t <= t_ramp + t_cruise) return ramp_angle + v_top * (t - t_ramp);
  const double t_end = 2.0 * t_ramp + t_cruise;
  if (t >= t_end) return angle;
  const double left = t_end - t;
  return angle - 0.5 * a * left * left;
}

}  // namespace

SampledTrajectory SampleVendorCycle(const TorqueEnvelope& envelope, double metres_per_rad,
                                    double angle_rad, const VendorSettings& settings,
                                    const VendorPrediction& prediction, int samples) {
  const double a_cmd = RpmPerSToRadPerS2(settings.acc_limit_rpm_s);
  const double v_cmd = std::min(RpmToRadPerS(settings.vel_limit_rpm), envelope.speed_cap_rad_s());
  const AccelerationProfile up(CapAcceleration(envelope.drive_acceleration(), a_cmd), v_cmd);
  const AccelerationProfile down(CapAcceleration(envelope.brake_acceleration(), a_cmd), v_cmd);
  const double peak = RpmToRadPerS(prediction.peak_speed_rpm);
  const AccelerationProfile::State up_end = up.AtSpeed(std::min(peak, up.top_speed()));
  const double t_up = up_end.time_s;
  const double t_cruise_end = t_up + prediction.cruise_time_s;
  const double t_move = prediction.move_time_s;
  const double period = 1.0 / prediction.predicted_cycle_hz;

  // The outward move at `t` [s] from its start (rest at the far end after it).
  const auto outward = [&](double t) {
    MoveState m;
    if (t <= t_up) {
      const AccelerationProfile::State s = up.AtTime(t);
      m = {s.angle_rad, s.speed_rad_s, up.AccelerationAt(s.speed_rad_s)};
    } else if (t <= t_cruise_end) {
      m = {up_end.angle_rad + peak * (t - t_up), peak, 0.0};
    } else if (t < t_move) {
      // Braking is accelerating from rest under the braking envelope, reversed.
      const AccelerationProfile::State s = down.AtTime(t_move - t);
      m = {angle_rad - s.angle_rad, s.speed_rad_s, -down.AccelerationAt(s.speed_rad_s)};
    } else {
      m = {angle_rad, 0.0, 0.0};
    }
    return m;
  };

  SampledTrajectory out;
  out.Resize(samples + 1);
  for (int k = 0; k <= samples; ++k) {
    const double t = period * static_cast<double>(k) / samples;
    MoveState m;
    if (t < 0.5 * period) {
      m = outward(t);
    } else {  // the return mirrors the outward move in space
      m = outward(t - 0.5 * period);
      m = {angle_rad - m.angle_rad, -m.speed_rad_s, -m.accel_rad_s2};
    }
    if (k == samples) m = {0.0, 0.0, 0.0};
    out.time_s[k] = t;
    out.position_m[k] = m.angle_rad * metres_per_rad;
    out.velocity_m_s[k] = m.speed_rad_s * metres_per_rad;
    out.acceleration_m_s2[k] = m.accel_rad_s2 * metres_per_rad;
    out.net_torque_n_m[k] = m.accel_rad_s2 * envelope.inertia_kg_m2();
    out.motor_torque_n_m[k] =
        m.speed_rad_s == 0.0 ? 0.0 : out.net_torque_n_m[k] + envelope.FrictionTorque(m.speed_rad_s);
    out.speed_rpm[k] = RadPerSToRpm(m.speed_rad_s);
  }
  return out;
}

double MaxFollowingErrorRad(const TorqueEnvelope& envelope, double angle_rad,
                            const VendorSettings& settings, const VendorPrediction& prediction) {
  const double a_cmd = RpmPerSToRadPerS2(settings.acc_limit_rpm_s);
  const double v_cmd = std::min(RpmToRadPerS(settings.vel_limit_rpm), envelope.speed_cap_rad_s());
  // A half period long enough to hold the move: positions past its end are at rest.
  VendorPrediction p = prediction;
  p.predicted_cycle_hz = 0.5 / prediction.move_time_s;
  const SampledTrajectory move =
      SampleVendorCycle(envelope, 1.0, angle_rad, settings, p, 2 * kFollowingSamples);
  double worst = 0.0;
  for (int k = 0; k <= kFollowingSamples; ++k) {
    const double commanded = CommandedAngle(angle_rad, v_cmd, a_cmd, move.time_s[k]);
    worst = std::max(worst, commanded - move.position_m[k]);
  }
  return worst;
}

}  // namespace shuttle::planner
