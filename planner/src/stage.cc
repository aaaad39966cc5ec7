// Effective inertia, friction torques and validation of the stage model.
#include "shuttle/planner/stage.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Magnitudes past these are no stage; they would only overflow the planner.
constexpr double kMaxMagnitude = 1e9;
constexpr double kMinPositive = 1e-12;

absl::Status RequirePositive(const char* field, double value) {
  if (std::isfinite(value) && value >= kMinPositive && value <= kMaxMagnitude) {
    return absl::OkStatus();
  }
  return base::InvalidField(field, value,
                            absl::StrCat("must be in [", kMinPositive, ", ", kMaxMagnitude, "]"));
}

absl::Status RequireNonNegative(const char* field, double value) {
  if (std::isfinite(value) && (value == 0.0 || (value >= kMinPositive && value <= kMaxMagnitude))) {
    return absl::OkStatus();
  }
  return base::InvalidField(
      field, value, absl::StrCat("must be 0 or in [", kMinPositive, ", ", kMaxMagnitude, "]"));
}

}  // namespace

double BallScrew::Inertia() const {
  if (inertia_kg_m2.has_value()) return *inertia_kg_m2;
  const double d2 = diameter_m * diameter_m;
  return kPi * density_kg_m3 * length_m * d2 * d2 / 32.0;
}

double StageModel::MetresPerRadian() const { return screw.lead_m / kTwoPi; }

double StageModel::PlatformInertia() const {
  const double r = MetresPerRadian();
  return (platform_mass_kg + load_mass_kg) * r * r;
}

double StageModel::EffectiveInertia() const {
  if (measured_inertia_kg_m2.has_value()) return *measured_inertia_kg_m2;
  return screw.Inertia() + coupling_inertia_kg_m2 + PlatformInertia() +
         motor.rotor_inertia_kg_m2;
}

double StageModel::CoulombTorque() const {
  if (measured_coulomb_n_m.has_value()) return *measured_coulomb_n_m;
  return rail_friction_coefficient * (platform_mass_kg + load_mass_kg) * gravity_m_s2 *
         screw.lead_m / (kTwoPi * screw.efficiency);
}

absl::Status StageModel::Validate() const {
  if (absl::Status s = motor.Validate(); !s.ok()) return base::InField("motor", s);
  if (screw.inertia_kg_m2.has_value()) {
    if (absl::Status s = RequireNonNegative("screw.inertia_kg_m2", *screw.inertia_kg_m2);
        !s.ok()) {
      return s;
    }
  } else {
    for (auto [field, value] : {std::pair{"screw.diameter_m", screw.diameter_m},
                                std::pair{"screw.length_m", screw.length_m},
                                std::pair{"screw.density_kg_m3", screw.density_kg_m3}}) {
      if (absl::Status s = RequirePositive(field, value); !s.ok()) return s;
    }
  }
  if (!(std::isfinite(screw.lead_m) && screw.lead_m >= 1e-6 && screw.lead_m <= 10.0)) {
    return base::InvalidField("screw.lead_m", screw.lead_m, "must be in [1e-6, 10] m");
  }
  // Below 1 % no screw drives anything (lead screws run 20-80 %, ball
  // screws 90 %+); a subnormal one would make the friction infinite.
  if (!(std::isfinite(screw.efficiency) && screw.efficiency >= 0.01 && screw.efficiency <= 1.0)) {
    return base::InvalidField("screw.efficiency", screw.efficiency, "must be in [0.01, 1]");
  }
  for (auto [field, value] :
       {std::pair{"coupling_inertia_kg_m2", coupling_inertia_kg_m2},
        std::pair{"platform_mass_kg", platform_mass_kg}, std::pair{"load_mass_kg", load_mass_kg},
        std::pair{"rail_friction_coefficient", rail_friction_coefficient},
        std::pair{"viscous_damping_n_m_s_per_rad", viscous_damping_n_m_s_per_rad},
        std::pair{"gravity_m_s2", gravity_m_s2}, std::pair{"torque_floor_n_m", torque_floor_n_m},
        std::pair{"travel_m", travel_m}}) {
    if (absl::Status s = RequireNonNegative(field, value); !s.ok()) return s;
  }
  if (measured_inertia_kg_m2.has_value()) {
    if (absl::Status s = RequirePositive("measured_inertia_kg_m2", *measured_inertia_kg_m2);
        !s.ok()) {
      return s;
    }
  }
  if (measured_coulomb_n_m.has_value()) {
    if (absl::Status s = RequireNonNegative("measured_coulomb_n_m", *measured_coulomb_n_m);
        !s.ok()) {
      return s;
    }
  }
  const double inertia = EffectiveInertia();
  if (!(std::isfinite(inertia) && inertia > 0.0)) {
    // The sum of several fields, not one of them: an error on the stage as
    // a whole (its holder names it).
    return base::InvalidField("", absl::StrCat("effective inertia = ", inertia,
                                               " kg m^2: the parts must add up to a finite, "
                                               "positive inertia"));
  }
  return absl::OkStatus();
}

}  // namespace shuttle::planner
