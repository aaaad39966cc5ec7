// The time-optimal stroke: accelerate on the drive envelope, brake on the
// braking envelope, switch where they meet at the stroke.
#include "shuttle/planner/time_optimal.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/planner_options.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The two from-rest tables of a move: accelerating on the drive envelope and,
// time-reversed, braking on the braking envelope, both capped at the motor's
// speed limit.
struct MoveTables {
  AccelerationProfile up;
  AccelerationProfile down;
  explicit MoveTables(const TorqueEnvelope& env)
      : up(env.drive_acceleration(), env.speed_cap_rad_s()),
        down(env.brake_acceleration(), env.speed_cap_rad_s()) {}

  // Distance left over [rad] when braking starts from `s`, a state of the
  // accelerating table: negative before the switch, rising through zero at
  // it. Parametrised by time, which stays well conditioned where the speed
  // creeps up to an asymptote.
  double Excess(const AccelerationProfile::State& s, double stroke_rad) const {
    return s.angle_rad + down.AtSpeed(s.speed_rad_s).angle_rad - stroke_rad;
  }
};

// The switch time [s] of a move that brakes before the top speed: the root
// of excess(t) = angle_up(t) + angle_down(speed_up(t)) - stroke on [0,
// t_hi], where excess(0) < 0 <= excess(t_hi). Both tables are closed forms,
// affine in speed piece by piece, so excess is smooth between the knots of
// the accelerating table and the times the speed crosses a knot of the
// braking one: the knots bracket the root in one pair of pieces, and there
// Newton steps on excess' = v (1 + a_up(v) / a_down(v)) converge in a few
// evaluations (a step leaving the bracket bisects it).
double SwitchTime(const MoveTables& tables, double stroke_rad, double t_hi) {
  const AccelerationProfile& up = tables.up;
  const AccelerationProfile& down = tables.down;
  double lo = 0.0, hi = t_hi;
  double e_lo = -stroke_rad, e_hi = tables.Excess(up.AtTime(t_hi), stroke_rad);
  if (e_hi <= 0.0) return t_hi;
  // The accelerating table's knots, then the braking table's (by speed).
  for (const AccelerationProfile::State& knot : up.knots()) {
    if (!(knot.time_s > lo && knot.time_s < hi)) continue;
    const double e = tables.Excess(knot, stroke_rad);
    (e < 0.0 ? lo : hi) = knot.time_s;
    (e < 0.0 ? e_lo : e_hi) = e;
    if (e >= 0.0) break;
  }
  const double v_lo = up.AtTime(lo).speed_rad_s, v_hi = up.AtTime(hi).speed_rad_s;
  for (const AccelerationProfile::State& knot : down.knots()) {
    if (!(knot.speed_rad_s > v_lo && knot.speed_rad_s < v_hi)) continue;
    const AccelerationProfile::State s = up.AtSpeed(knot.speed_rad_s);
    if (!(s.time_s > lo && s.time_s < hi)) continue;
    const double e = tables.Excess(s, stroke_rad);
    (e < 0.0 ? lo : hi) = s.time_s;
    (e < 0.0 ? e_lo : e_hi) = e;
  }
  // Newton from the secant point of the bracket.
  double t = lo - e_lo * (hi - lo) / (e_hi - e_lo);
  for (int i = 0; i < 100; ++i) {
    if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
    const AccelerationProfile::State s = up.AtTime(t);
    const double e = tables.Excess(s, stroke_rad);
    if (e == 0.0) return t;
    (e < 0.0 ? lo : hi) = t;
    const double a_down = down.AccelerationAt(s.speed_rad_s);
    const double slope = s.speed_rad_s * (1.0 + up.AccelerationAt(s.speed_rad_s) / a_down);
    const double next = slope > 0.0 && std::isfinite(slope) ? t - e / slope : 0.5 * (lo + hi);
    if (std::fabs(next - t) <= 1e-15 * t || hi - lo <= 1e-15 * hi)
      return next > lo && next < hi ? next : t;
    t = next;
  }
  return t;
}

TimeOptimalMove Solve(const TorqueEnvelope& env, const MoveTables& tables, double stroke_rad) {
  const AccelerationProfile& up = tables.up;
  const AccelerationProfile& down = tables.down;
  const auto excess = [&](double t) { return tables.Excess(up.AtTime(t), stroke_rad); };
  TimeOptimalMove m;
  double t_switch = 0.0;
  if (up.reaches_top() && excess(up.top().time_s) <= 0.0) {
    t_switch = up.top().time_s;  // the top speed is reached: hold it, then brake
    m.cruises = true;
    m.cruise_time_s = -excess(t_switch) / up.top_speed();
  } else {
    // excess(0) = -stroke < 0; once the stroke alone is covered it is >= 0.
    const double t_hi =
        std::min(up.TimeToAngle(stroke_rad), up.reaches_top() ? up.top().time_s : kInf);
    t_switch = SwitchTime(tables, stroke_rad, t_hi);
  }
  const AccelerationProfile::State at_switch = up.AtTime(t_switch);
  m.accelerate_time_s = t_switch;
  m.switch_speed_rad_s = at_switch.speed_rad_s;
  m.switch_angle_rad = at_switch.angle_rad + m.cruise_time_s * at_switch.speed_rad_s;
  m.brake_time_s = down.AtSpeed(m.switch_speed_rad_s).time_s;
  m.move_time_s = m.accelerate_time_s + m.cruise_time_s + m.brake_time_s;
  m.reaches_speed_cap = m.cruises && m.switch_speed_rad_s >= env.speed_cap_rad_s() * (1.0 - 1e-12);
  m.leans_on_floor = m.switch_speed_rad_s > env.floor_from_rad_s();
  return m;
}

// Kinematics of one outward move at time t in [0, t_move]: angle [rad],
// speed [rad/s], acceleration [rad/s^2].
struct MoveSample {
  double angle_rad, speed_rad_s, accel_rad_s2;
};

MoveSample OutwardAt(const TorqueEnvelope& env, const MoveTables& tables, const TimeOptimalMove& m,
                     double stroke_rad, double t) {
  const double inertia = env.inertia_kg_m2();
  if (t <= m.accelerate_time_s) {
    const AccelerationProfile::State s = tables.up.AtTime(t);
    const double a =
        m.cruises && t >= m.accelerate_time_s ? 0.0 : tables.up.AccelerationAt(s.speed_rad_s);
    return {s.angle_rad, s.speed_rad_s, a};
  }
  if (t < m.accelerate_time_s + m.cruise_time_s) {
    const double angle =
        tables.up.top().angle_rad + (t - m.accelerate_time_s) * m.switch_speed_rad_s;
    return {angle, m.switch_speed_rad_s, 0.0};
  }
  // Braking: the braking table from rest, run backwards from the end.
  const double to_go = std::max(m.move_time_s - t, 0.0);
  const AccelerationProfile::State s = tables.down.AtTime(std::min(to_go, m.brake_time_s));
  const double w = std::min(s.speed_rad_s, m.switch_speed_rad_s);
  return {stroke_rad - s.angle_rad, w, w > 0.0 ? -env.BrakeTorque(w) / inertia : 0.0};
}

}  // namespace

TimeOptimalMove SolveTimeOptimalMove(const TorqueEnvelope& envelope, double stroke_rad) {
  return Solve(envelope, MoveTables(envelope), stroke_rad);
}

void SampleTimeOptimalCycle(const TorqueEnvelope& envelope, double metres_per_rad,
                            double stroke_rad, double dwell_s, int nodes, SampledTrajectory& out) {
  const MoveTables tables(envelope);
  const TimeOptimalMove m = Solve(envelope, tables, stroke_rad);
  const double half = m.move_time_s + dwell_s;
  const double period = 2.0 * half;
  out.Resize(nodes + 1);
  for (int k = 0; k <= nodes; ++k) {
    const double t = period * static_cast<double>(k) / nodes;
    // The last sample closes the cycle: it repeats the first.
    const double t_eval = k == nodes ? 0.0 : t;
    const bool outward = t_eval < half;
    const double t_move = outward ? t_eval : t_eval - half;
    MoveSample s{stroke_rad, 0.0, 0.0};  // dwell at the far end (rest)
    if (t_move < m.move_time_s) s = OutwardAt(envelope, tables, m, stroke_rad, t_move);
    if (!outward) {  // the return move mirrors the outward one: x = D - x_out
      s = t_move < m.move_time_s
              ? MoveSample{stroke_rad - s.angle_rad, -s.speed_rad_s, -s.accel_rad_s2}
              : MoveSample{0.0, 0.0, 0.0};  // dwell at the start
    }
    out.time_s[k] = t;
    out.position_m[k] = s.angle_rad * metres_per_rad;
    out.velocity_m_s[k] = s.speed_rad_s * metres_per_rad;
    out.acceleration_m_s2[k] = s.accel_rad_s2 * metres_per_rad;
    out.net_torque_n_m[k] = s.accel_rad_s2 * envelope.inertia_kg_m2();
    out.motor_torque_n_m[k] = out.net_torque_n_m[k] + envelope.FrictionTorque(s.speed_rad_s);
    out.speed_rpm[k] = RadPerSToRpm(s.speed_rad_s);
  }
}

absl::Status TimeOptimalRequest::Validate(const StageModel& stage) const {
  SHUTTLE_RETURN_IF_ERROR(ValidateStroke(stage, stroke_m, "stroke_m"));
  SHUTTLE_RETURN_IF_ERROR(ValidateDelayMs("dwell_ms", dwell_ms));
  return ValidateNodes(paper_nodes, /*paper_steps=*/true, "paper_nodes");
}

absl::StatusOr<TimeOptimalPlan> PlanTimeOptimal(const StageModel& stage,
                                                const TimeOptimalRequest& request) {
  SHUTTLE_RETURN_IF_ERROR(base::InField("stage", stage.Validate()));
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  const EnvelopeOptions& envelope_options = request.envelope;
  SHUTTLE_ASSIGN_OR_RETURN(const TorqueEnvelope env,
                           TorqueEnvelope::Create(stage, envelope_options));
  return PlanTimeOptimal(stage, env, request);
}

absl::StatusOr<TimeOptimalPlan> PlanTimeOptimal(const StageModel& stage, const TorqueEnvelope& env,
                                                const TimeOptimalRequest& request,
                                                const KnownMaxRates& known) {
  SHUTTLE_RETURN_IF_ERROR(request.Validate(stage));
  const double r = stage.MetresPerRadian();
  const TimeOptimalMove m = SolveTimeOptimalMove(env, request.stroke_m / r);
  const double dwell_s = 1e-3 * request.dwell_ms;

  TimeOptimalPlan plan;
  plan.cycle_hz = 1.0 / (2.0 * (m.move_time_s + dwell_s));
  if (!(plan.cycle_hz <= kMaxCycleHz)) {
    return base::InvalidField(
        "stroke_m", request.stroke_m,
        absl::StrCat("so short that its time-optimal rate ", plan.cycle_hz,
                     " Hz is past the planner's bound of ", kMaxCycleHz, " Hz"));
  }
  plan.stroke_m = request.stroke_m;
  plan.dwell_ms = request.dwell_ms;
  plan.move_time_s = m.move_time_s;
  plan.accelerate_time_s = m.accelerate_time_s;
  plan.cruise_time_s = m.cruise_time_s;
  plan.brake_time_s = m.brake_time_s;
  plan.peak_speed_rpm = RadPerSToRpm(m.switch_speed_rad_s);
  plan.switch_speed_rpm = plan.peak_speed_rpm;
  plan.switch_position_m = m.switch_angle_rad * r;
  plan.reaches_speed_cap = m.reaches_speed_cap;
  plan.leans_on_torque_floor = m.leans_on_floor;

  // The symmetric max rate on the same envelope, exact and paper-stepped,
  // with the same per-move dwell: like with like.
  const auto with_dwell = [dwell_s](double hz) { return 1.0 / (1.0 / hz + 2.0 * dwell_s); };
  PlannerOptions rates;
  rates.envelope = request.envelope;
  rates.mode = PlannerMode::kPhysical;
  double symmetric_hz = 0.0, paper_hz = 0.0;
  // A known rate past the planner's bound fails as solving it would.
  for (const std::optional<double>& hz : {known.symmetric_hz, known.paper_hz}) {
    if (hz.has_value() && !(*hz <= kMaxCycleHz)) {
      return base::InvalidField(
          "stroke_m", request.stroke_m,
          absl::StrCat("so short that its max rate ", *hz, " Hz is past the planner's bound of ",
                       kMaxCycleHz, " Hz"));
    }
  }
  if (known.symmetric_hz.has_value()) {
    symmetric_hz = *known.symmetric_hz;
  } else {
    SHUTTLE_ASSIGN_OR_RETURN(symmetric_hz, MaxRateHz(stage, env, request.stroke_m, rates));
  }
  if (known.paper_hz.has_value()) {
    paper_hz = *known.paper_hz;
  } else {
    rates.mode = PlannerMode::kPaper;
    rates.nodes = request.paper_nodes;
    SHUTTLE_ASSIGN_OR_RETURN(paper_hz, MaxRateHz(stage, env, request.stroke_m, rates));
  }
  plan.symmetric_cycle_hz = with_dwell(symmetric_hz);
  plan.paper_method_cycle_hz = with_dwell(paper_hz);
  plan.gain_over_symmetric = plan.cycle_hz / plan.symmetric_cycle_hz - 1.0;
  plan.gain_over_paper = plan.cycle_hz / plan.paper_method_cycle_hz - 1.0;

  if (m.reaches_speed_cap) {
    plan.binding = {Limit::kSpeedCap, plan.peak_speed_rpm,
                    absl::StrFormat("cruises at the motor's speed limit for %.4g ms per move",
                                    1e3 * m.cruise_time_s)};
  } else if (m.leans_on_floor) {
    plan.binding = {Limit::kTorqueFloor, plan.peak_speed_rpm,
                    "the motor curve minus friction falls below the model's torque floor; the "
                    "floor, not the curve, sets the accelerating torque at speed"};
  } else if (m.cruises) {
    plan.binding = {Limit::kTorqueEnvelope, plan.peak_speed_rpm,
                    "the motor curve ends with torque left below the speed limit: the speed "
                    "holds at the curve's end"};
  } else {
    plan.binding = {Limit::kTorqueEnvelope, plan.peak_speed_rpm,
                    "peak torque minus friction up to the switch, peak torque plus friction "
                    "braking"};
  }
  return plan;
}

}  // namespace shuttle::planner
