// Energy per cycle (METHOD.md §5) from a sampled trajectory: mechanical
// work at the shaft, split into motoring and regenerated parts, and an
// electrical-side estimate.
//
// Model, stated:
//  - Shaft power P = T_motor w. Its positive part is motoring work, its
//    negative part is mechanical energy the load returns (regenerated).
//    Over a closed cycle their difference is what friction dissipated.
//  - Electrical power at the drive's input: P_e = T_motor w + T_motor^2 / K_m^2,
//    the shaft power plus copper loss, K_m = k_t / sqrt(R) being the motor
//    constant [N m / sqrt(W)]. Iron, switching and drive losses are ignored.
//  - Where P_e < 0 the power flows back; a share eta (regen_efficiency) of it
//    reaches the bus and is recovered (0 with a shunt that burns it, near 1
//    with a regenerative supply).
// Between samples the powers are taken linear in time, with their positive
// and negative parts split at the zero crossing.
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

// A placeholder motor constant of the order of a NEMA 34 servo's; set the motor's.
inline constexpr double kDefaultMotorConstant = 0.2;    // [N m / sqrt(W)]
inline constexpr double kDefaultRegenEfficiency = 0.8;  // [-]

struct EnergyOptions {
  double motor_constant_n_m_per_sqrt_w = kDefaultMotorConstant;  // [N m/sqrt(W)] in [1e-6, 1e6]
  double regen_efficiency = kDefaultRegenEfficiency;             // [-] in [0, 1]

  // Checks every field; messages name the field and value.
  absl::Status Validate() const;
};

struct CycleEnergy {
  double period_s = 0.0;                 // [s]
  double motoring_work_j = 0.0;          // [J] integral of max(T w, 0): the motor drives the load
  double regenerated_work_j = 0.0;       // [J] integral of max(-T w, 0): the load drives the motor
  double net_mechanical_work_j = 0.0;    // [J] motoring - regenerated
  double friction_work_j = 0.0;          // [J] integral of friction(w) w: dissipated by friction
  double copper_loss_j = 0.0;            // [J] integral of T^2 / K_m^2
  double electrical_input_j = 0.0;       // [J] integral of max(P_e, 0)
  double electrical_returned_j = 0.0;    // [J] eta * integral of max(-P_e, 0): recovered at the bus
  double net_electrical_j = 0.0;         // [J] input - returned, per cycle
  double regenerated_share = 0.0;        // [-] returned / input (0 when nothing is drawn)
  double mechanical_regen_share = 0.0;   // [-] regenerated / motoring work at the shaft
  double mean_electrical_power_w = 0.0;  // [W] net electrical energy / period
  double peak_mechanical_power_w = 0.0;  // [W] max |T w| over the samples
};

// Computes the energy of one cycle of `cycle` (samples at increasing times;
// the last closes the cycle; its motor_torque_n_m, net_torque_n_m and
// speed_rpm columns are read; friction = motor - net torque).
absl::StatusOr<CycleEnergy> ComputeCycleEnergy(const SampledTrajectory& cycle,
                                               const EnergyOptions& options = {});

}  // namespace shuttle::planner
