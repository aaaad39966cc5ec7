// The periodic fixed-rate plan (METHOD.md §5): keep the period of a desired
// profile and scale its amplitude to the largest stroke that the motor can
// drive at every node, so the result is exactly periodic (it is the profile,
// scaled), unlike the paper's real-torque branch, which caps the torque and
// integrates open loop.
//
// A node is feasible when the motor torque I_eff alpha + friction(w) is
// within +-T_m'(|w|), the effective motor curve with the torque floor
// (TorqueEnvelope::MotorTorque), so friction helps braking; and the profile's
// peak speed is within the motor's speed limit; and the stroke within the
// stage travel.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/motor.h"
#include "shuttle/planner/profile.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

struct PeriodicPlanRequest {
  ProfileSpec profile;    // the shape whose period is kept
  double cycle_hz = 2.0;  // [Hz] in [kMinCycleHz, kMaxCycleHz], kept
  int nodes = 200;        // [-] samples per cycle, in [kMinNodes, kMaxNodes]
  EnvelopeOptions envelope;  // which manufacturer curve bounds the torque; friction or not

  // Checks every field; messages name the field and value.
  absl::Status Validate() const;
  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

struct PeriodicPlan {
  double stroke_m = 0.0;               // [m] the largest feasible one-way stroke
  double cycle_hz = 0.0;               // [Hz] as requested
  double speed_cap_stroke_m = 0.0;     // [m] the stroke at which the peak speed meets the cap
  SampledTrajectory trajectory;        // the profile at stroke_m, with its net and motor torques
  double peak_rpm = 0.0;               // [rpm] of the profile at stroke_m
  double peak_motor_torque_n_m = 0.0;  // [N m] max over nodes of |T_motor|
  double rms_motor_torque_n_m = 0.0;   // [N m] over the cycle
  // [-] max over nodes of |T_motor| / T_m'(|w|): 1 (to 1e-12) where the
  // torque binds; below 1 when the speed cap or the travel bound first, or
  // when the bound is a jump of the envelope (a curve ending with torque left).
  double torque_utilisation = 0.0;
  int binding_node = 0;        // [-] the node that leaves the envelope first past the stroke
  double binding_phase = 0.0;  // [-] its phase in [0, 1]
  bool leans_on_torque_floor = false;  // the binding node's bound is the floor, not the curve
  BindingConstraint binding;           // torque_envelope / torque_floor / speed_cap / travel
};

// Plans the largest exactly periodic cycle of the request's profile at its
// rate on `stage`: a bisection on the amplitude, after a coarse scan that
// guards against a feasible set with gaps.
absl::StatusOr<PeriodicPlan> PlanPeriodic(const StageModel& stage,
                                          const PeriodicPlanRequest& request);
// The same on an envelope already built for `stage` with request.envelope
// (a Plan builds its envelope once and passes it to every report).
absl::StatusOr<PeriodicPlan> PlanPeriodic(const StageModel& stage, const TorqueEnvelope& envelope,
                                          const PeriodicPlanRequest& request);

}  // namespace shuttle::planner
