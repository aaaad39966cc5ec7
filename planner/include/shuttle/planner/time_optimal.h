// The time-optimal rest-to-rest stroke (METHOD.md §5): accelerate on the
// drive envelope alpha_max(w), brake on the larger braking envelope
// (T_m'(w) + tau_c + b w) / I_eff (friction helps braking), and switch where
// the two meet at the stroke; cruise at the speed cap if it is reached.
//
// Why it is optimal: the move time is the integral of d(theta) / w(theta),
// and at every angle no admissible motion can be faster than the speed of
// full acceleration from the start, nor faster than the speed from which
// full braking still stops at the stroke, nor faster than the cap. The
// motion that follows the lowest of the three everywhere is admissible, so it
// has the least time. The symmetric max trajectory (PlanMaxRate) brakes on
// the drive envelope instead, so it is never faster on the same envelope.
#pragma once

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/motor.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

// One time-optimal move on an envelope, in motor units.
struct TimeOptimalMove {
  double move_time_s = 0.0;         // [s] rest to rest
  double accelerate_time_s = 0.0;   // [s] on the drive envelope
  double cruise_time_s = 0.0;       // [s] holding the top speed (0 unless it is reached)
  double brake_time_s = 0.0;        // [s] on the braking envelope
  double switch_angle_rad = 0.0;    // [rad] from the start, where braking begins
  double switch_speed_rad_s = 0.0;  // [rad/s] speed when braking begins: the peak speed
  bool cruises = false;             // the top speed is reached and held before braking
  bool reaches_speed_cap = false;   // ... and that top speed is the motor's speed limit
  bool leans_on_floor = false;      // the motion runs where the torque floor sets the torque
};

// Solves the time-optimal move over `stroke_rad` [rad] > 0 on `envelope`:
// one bracketed root solve over the accelerating time, all motion in closed
// form.
TimeOptimalMove SolveTimeOptimalMove(const TorqueEnvelope& envelope, double stroke_rad);

// Fills `out` with one cycle of time-optimal moves, out and back, with
// `dwell_s` [s] of rest after each, sampled at `nodes` (>= 2) + 1 instants
// t_k = k T / nodes (the last closes the cycle), T = 2 (t_move + dwell).
// Braking samples carry the motor torque -T_m'(w), the effective curve.
void SampleTimeOptimalCycle(const TorqueEnvelope& envelope, double metres_per_rad,
                            double stroke_rad, double dwell_s, int nodes, SampledTrajectory& out);

struct TimeOptimalRequest {
  double stroke_m = 0.04;  // [m] one way, in [kMinStrokeM, kMaxStrokeM] and within the travel
  double dwell_ms = 0.0;   // [ms] in [0, 60000]: rest at each end of the stroke
  EnvelopeOptions envelope;  // which manufacturer curve bounds the torque; friction or not
  int paper_nodes = 200;  // [-] nodes per cycle of the paper-mode comparison, a multiple of 4

  // Checks every field against `stage`; messages name the field and value.
  absl::Status Validate(const StageModel& stage) const;
  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

struct TimeOptimalPlan {
  double cycle_hz = 0.0;           // [Hz] f_opt = 1 / (2 (t_move + dwell))
  double stroke_m = 0.0;           // [m] one way
  double dwell_ms = 0.0;           // [ms] rest after each move
  double move_time_s = 0.0;        // [s] one move, rest to rest
  double accelerate_time_s = 0.0;  // [s] per move
  double cruise_time_s = 0.0;      // [s] per move
  double brake_time_s = 0.0;       // [s] per move
  double peak_speed_rpm = 0.0;     // [rpm] the highest speed of the move
  double switch_speed_rpm = 0.0;   // [rpm] where braking begins (= peak speed)
  double switch_position_m = 0.0;  // [m] from the start of the stroke, where braking begins
  bool reaches_speed_cap = false;
  bool leans_on_torque_floor = false;  // the floor, not the motor curve, set the torque at speed
  // [Hz] the symmetric max-trajectory rate on the same envelope with exact
  // integration (PlanMaxRate, physical mode), with the same dwell added per
  // move; never above cycle_hz.
  double symmetric_cycle_hz = 0.0;
  // [Hz] the paper-compatible rate (PlanMaxRate, paper mode, paper_nodes),
  // with the same dwell: its coarse stepping moves it by a few percent.
  double paper_method_cycle_hz = 0.0;
  double gain_over_symmetric = 0.0;  // [-] cycle_hz / symmetric_cycle_hz - 1, >= 0
  double gain_over_paper = 0.0;      // [-] cycle_hz / paper_method_cycle_hz - 1 (either sign)
  BindingConstraint binding;         // speed_cap, torque_floor or torque_envelope
};

// Plans the time-optimal stroke on `stage` and reports it beside the
// symmetric and paper-compatible max rates for the same stroke and dwell.
absl::StatusOr<TimeOptimalPlan> PlanTimeOptimal(const StageModel& stage,
                                                const TimeOptimalRequest& request);

// Max rates [Hz, no dwell] of the same stroke a caller already has (a Plan's
// own answer), so the report does not solve them again.
struct KnownMaxRates {
  std::optional<double> symmetric_hz;  // physical mode
  std::optional<double> paper_hz;      // paper mode at the request's paper_nodes
};

// The same on an envelope built for `stage` with the request's torque level
// and friction (precondition, like `stage` being valid); rates in `known`
// are taken as they are.
absl::StatusOr<TimeOptimalPlan> PlanTimeOptimal(const StageModel& stage,
                                                const TorqueEnvelope& envelope,
                                                const TimeOptimalRequest& request,
                                                const KnownMaxRates& known = {});

}  // namespace shuttle::planner
