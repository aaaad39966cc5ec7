// The reference stage's values, from shared/data/reference/stage.json.
#include "shuttle/planner/reference_stage.h"

#include <cstdlib>

#include "shuttle/planner/motor_catalog.h"

namespace shuttle::planner {

StageModel ReferenceStage(double load_kg) {
  StageModel stage;
  stage.name = kReferenceStageName;
  absl::StatusOr<MotorModel> motor = EmbeddedMotor(kReferenceMotorName);
  if (!motor.ok()) std::abort();  // embedded at build time and checked by the tests
  stage.motor = *std::move(motor);
  // 16 mm steel screw, 5 mm lead; the length 0.41 m is the one that the
  // paper's screw inertia 2.067e-5 kg m^2 implies at 7850 kg/m^3.
  stage.screw.diameter_m = 0.016;
  stage.screw.length_m = 0.41;
  stage.screw.density_kg_m3 = 7850.0;
  stage.screw.lead_m = 0.005;
  stage.screw.efficiency = 0.96;
  stage.coupling_inertia_kg_m2 = 7.958e-6;
  stage.platform_mass_kg = 2.0;
  stage.load_mass_kg = load_kg;
  stage.rail_friction_coefficient = 0.003;
  stage.viscous_damping_n_m_s_per_rad = 0.01;
  stage.gravity_m_s2 = 9.81;
  stage.torque_floor_n_m = 0.1;
  // Not in the paper: the usable travel assumed for the 0.41 m screw (its
  // longest tested stroke is 10 cm). Configure the real value per stage.
  stage.travel_m = 0.30;
  return stage;
}

}  // namespace shuttle::planner
