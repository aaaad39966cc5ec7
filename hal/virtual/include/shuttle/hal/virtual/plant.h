// The simulated mechanics: a rigid body at I_eff (motor, screw, coupling,
// platform and load) driven by the motor torque against friction, advanced
// by semi-implicit Euler; and the motor's torque saturation on the
// effective torque-speed curve T_m'(|w|) of the planner's envelope
// (METHOD.md §1), so planner and simulator share one envelope.
//
// Friction: viscous b w plus Coulomb tau_c with a stick-slip treatment that
// is stable at zero speed (Karnopp): at rest the body stays at rest while
// |motor torque| <= tau_c; a step that would carry the speed through zero
// stops it there and spends the rest of the step on breakaway only if the
// motor torque exceeds tau_c. The plant's friction is the stage model's plus
// any injected extra; the servo knows only the stage model's.
#pragma once

#include "shuttle/planner/envelope.h"

namespace shuttle::hal::virtual_stage {

struct PlantParameters {
  double inertia_kg_m2 = 0.0;          // [kg m^2] > 0
  double coulomb_n_m = 0.0;            // [N m] >= 0, stage model + extra
  double viscous_n_m_s_per_rad = 0.0;  // [N m s/rad] >= 0, stage model + extra
};

class Plant {
 public:
  explicit Plant(const PlantParameters& parameters);

  // Places the body at `angle_rad` [rad] at rest.
  void Reset(double angle_rad);
  // Advances `dt_s` [s] under the motor torque `torque_n_m` [N m].
  void Step(double torque_n_m, double dt_s);

  // Sets the friction (a wearing stage's, which rises with its cycles).
  void SetFriction(double coulomb_n_m, double viscous_n_m_s_per_rad) {
    parameters_.coulomb_n_m = coulomb_n_m;
    parameters_.viscous_n_m_s_per_rad = viscous_n_m_s_per_rad;
  }

  double angle_rad() const { return angle_rad_; }
  double speed_rad_s() const { return speed_rad_s_; }
  const PlantParameters& parameters() const { return parameters_; }

 private:
  PlantParameters parameters_;
  double inv_inertia_;
  double angle_rad_ = 0.0;
  double speed_rad_s_ = 0.0;
};

// Returns `demand_n_m` [N m] clamped to +/- the envelope's effective motor
// torque T_m'(|speed_rad_s|); sets `saturated` when it had to clamp.
double SaturateTorque(const planner::TorqueEnvelope& envelope, double demand_n_m,
                      double speed_rad_s, bool& saturated);

}  // namespace shuttle::hal::virtual_stage
