// Thermal check of a cycle (METHOD.md §5): can the motor hold a plan
// continuously, and if not, for how long?
//
// Model, stated:
//  - The manufacturer's rated (continuous) curve is read as an RMS-torque
//    limit: a cycle can be run indefinitely when its RMS motor torque is at
//    most the rated torque at the cycle's RMS speed.
//  - Heating is first order with one time constant tau: the temperature rise
//    approaches a steady state proportional to T_rms^2 (copper loss), as
//    rise(t) = rise_ss (1 - exp(-t / tau)) from cold; the rated torque is the
//    one whose steady state is the allowed rise.
//  - So with T_rms > T_rated, the time from cold until the allowed rise is
//    t_allow = -tau ln(1 - (T_rated / T_rms)^2).
// Cycles far shorter than tau are assumed (the rise ripples little within
// one cycle); the default tau is a placeholder of the order of a NEMA 34
// servo's winding-to-ambient time constant: set the motor's value.
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/motor.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

inline constexpr double kDefaultThermalTimeConstantS = 600.0;  // [s]

struct ThermalOptions {
  double time_constant_s = kDefaultThermalTimeConstantS;  // [s] in [1e-3, 1e7]

  // Checks every field; messages name the field and value.
  absl::Status Validate() const;
};

struct ThermalCheck {
  double period_s = 0.0;          // [s] the cycle's duration
  double rms_torque_n_m = 0.0;    // [N m] RMS motor torque over the cycle
  double peak_torque_n_m = 0.0;   // [N m] max |motor torque|
  double rms_speed_rpm = 0.0;     // [rpm] RMS motor speed over the cycle
  double rated_torque_n_m = 0.0;  // [N m] the rated curve at the RMS speed
  // [-] (T_rms / T_rated)^2: the steady-state temperature rise over the
  // allowed rise; <= 1 holds continuously.
  double thermal_load = 0.0;
  bool continuous = true;  // T_rms <= T_rated
  // [s] from cold until the allowed rise is reached; +inf when continuous,
  // 0 when the rated torque at that speed is 0.
  double time_allowed_s = 0.0;
  double time_constant_s = 0.0;  // [s] the tau used
  BindingConstraint binding;     // thermal when not continuous, else none
};

// Checks one cycle of `cycle` (samples at increasing times; the last closes
// the cycle; its motor_torque_n_m and speed_rpm columns are read) against
// the rated curve of `motor`. Fails when the motor has no rated curve or the
// samples are not a usable cycle.
absl::StatusOr<ThermalCheck> CheckThermal(const MotorModel& motor, const SampledTrajectory& cycle,
                                          const ThermalOptions& options = {});

}  // namespace shuttle::planner
