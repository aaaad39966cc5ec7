// Stage model: the drive (ball screw), the moving masses, friction and the
// torque floor, with the effective inertia the motor sees (METHOD.md §1).
#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "shuttle/planner/motor.h"

namespace shuttle::planner {

// A ball screw turned by the motor through a coupling.
struct BallScrew {
  double diameter_m = 0.016;         // [m], > 0
  double length_m = 0.41;            // [m], > 0
  double density_kg_m3 = 7850.0;     // [kg/m^3], > 0 (steel)
  double lead_m = 0.005;             // [m/rev], > 0: platform travel per motor revolution
  double efficiency = 0.96;          // [-], in (0, 1]
  std::optional<double> inertia_kg_m2;  // [kg m^2]: catalogue value; overrides the geometry

  // Returns the screw inertia [kg m^2]: the catalogue value when given, else
  // a solid cylinder pi*rho*l*d^4/32.
  double Inertia() const;
};

struct StageModel {
  std::string name;                     // e.g. "reference"
  MotorModel motor;
  BallScrew screw;
  double coupling_inertia_kg_m2 = 0.0;  // [kg m^2], >= 0
  double platform_mass_kg = 0.0;        // [kg], >= 0
  double load_mass_kg = 0.0;            // [kg], >= 0: carried on the platform
  double rail_friction_coefficient = 0.0;        // [-], >= 0 (mu_rail)
  double viscous_damping_n_m_s_per_rad = 0.0;    // [N m s/rad], >= 0 (b, at the motor shaft)
  double gravity_m_s2 = 9.81;                    // [m/s^2], >= 0
  double torque_floor_n_m = 0.0;  // [N m], >= 0: least accelerating torque the model allows
  double travel_m = 0.0;          // [m], >= 0: usable one-way travel; 0 = not limited
  // Measured values (identification) that replace the models when set. A
  // measured inertia holds at the load it was measured with: it does not
  // follow load_mass_kg.
  std::optional<double> measured_inertia_kg_m2;    // [kg m^2], > 0: replaces the geometry's I_eff
  std::optional<double> measured_coulomb_n_m;      // [N m], >= 0: replaces the rail friction's

  // Returns I_eff [kg m^2] = screw + coupling + platform(+load) + rotor, or
  // the measured value when set.
  double EffectiveInertia() const;
  // Returns the translating mass reflected to the motor [kg m^2].
  double PlatformInertia() const;
  // Returns the Coulomb friction torque at the motor [N m]:
  // mu * (m_p + m_l) * g * L / (2 pi eta), or the measured value when set.
  double CoulombTorque() const;
  // Returns metres of platform travel per radian of motor angle [m/rad].
  double MetresPerRadian() const;

  // Checks every field; messages name the field and the value.
  absl::Status Validate() const;
};

}  // namespace shuttle::planner
