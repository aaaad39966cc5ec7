// Shared test helpers for the planner.
#include "test_support.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace shuttle::planner::testing {

::testing::AssertionResult NearRelative(double actual, double expected, double rel_tol) {
  const double err = std::fabs(actual - expected);
  if (std::isfinite(actual) && err <= rel_tol * std::fabs(expected)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << absl::StrFormat(
             "actual %.12g vs expected %.12g: relative error %.3g > %.3g", actual, expected,
             err / std::fabs(expected), rel_tol);
}

PropertyConfig& Properties() {
  static PropertyConfig config;
  return config;
}

StageModel RandomStage(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto log_uniform = [&](double lo, double hi) {
    return lo * std::pow(hi / lo, u(rng));
  };
  StageModel s;
  s.name = "random";
  s.motor.name = "random-motor";
  s.motor.max_speed_rpm = log_uniform(500.0, 6000.0);
  s.motor.rotor_inertia_kg_m2 = log_uniform(1e-6, 1e-3);
  s.motor.encoder_counts_per_rev = std::pow(2.0, std::floor(8.0 + 8.0 * u(rng)));
  const int points = 2 + static_cast<int>(u(rng) * 5.0);
  double torque = log_uniform(0.2, 20.0);
  double rpm = 0.0;
  for (int i = 0; i < points; ++i) {
    s.motor.peak.points.push_back({rpm, torque});
    s.motor.rated.points.push_back({rpm, 0.4 * torque});
    rpm += log_uniform(100.0, 2000.0);
    torque *= u(rng);
  }
  s.screw.lead_m = log_uniform(0.001, 0.05);
  s.screw.diameter_m = log_uniform(0.006, 0.04);
  s.screw.length_m = log_uniform(0.1, 1.5);
  s.coupling_inertia_kg_m2 = log_uniform(1e-7, 1e-4);
  s.platform_mass_kg = log_uniform(0.1, 20.0);
  s.load_mass_kg = u(rng) < 0.3 ? 0.0 : log_uniform(0.1, 50.0);
  s.rail_friction_coefficient = u(rng) < 0.2 ? 0.0 : log_uniform(1e-4, 0.05);
  s.viscous_damping_n_m_s_per_rad = u(rng) < 0.2 ? 0.0 : log_uniform(1e-5, 0.02);
  s.torque_floor_n_m = u(rng) < 0.2 ? 0.0 : log_uniform(1e-3, 0.5);
  // Keep the motor able to move at standstill, as Validate-able stages must.
  s.motor.peak.points.front().torque_n_m += 2.0 * s.CoulombTorque();
  s.motor.rated.points.front().torque_n_m += 2.0 * s.CoulombTorque();
  return s;
}

std::string StageToCode(const StageModel& s) {
  std::string code = "StageModel s;\n";
  absl::StrAppendFormat(&code, "s.motor.max_speed_rpm = %.17g;\n", s.motor.max_speed_rpm);
  absl::StrAppendFormat(&code, "s.motor.rotor_inertia_kg_m2 = %.17g;\n",
                        s.motor.rotor_inertia_kg_m2);
  absl::StrAppendFormat(&code, "s.motor.encoder_counts_per_rev = %.17g;\n",
                        s.motor.encoder_counts_per_rev);
  for (const CurvePoint& p : s.motor.peak.points) {
    absl::StrAppendFormat(&code, "s.motor.peak.points.push_back({%.17g, %.17g});\n", p.speed_rpm,
                          p.torque_n_m);
  }
  for (const CurvePoint& p : s.motor.rated.points) {
    absl::StrAppendFormat(&code, "s.motor.rated.points.push_back({%.17g, %.17g});\n", p.speed_rpm,
                          p.torque_n_m);
  }
  absl::StrAppendFormat(&code,
                        "s.screw.lead_m = %.17g; s.screw.diameter_m = %.17g; "
                        "s.screw.length_m = %.17g;\n",
                        s.screw.lead_m, s.screw.diameter_m, s.screw.length_m);
  absl::StrAppendFormat(&code,
                        "s.coupling_inertia_kg_m2 = %.17g; s.platform_mass_kg = %.17g; "
                        "s.load_mass_kg = %.17g;\n",
                        s.coupling_inertia_kg_m2, s.platform_mass_kg, s.load_mass_kg);
  absl::StrAppendFormat(&code,
                        "s.rail_friction_coefficient = %.17g; "
                        "s.viscous_damping_n_m_s_per_rad = %.17g; s.torque_floor_n_m = %.17g;\n",
                        s.rail_friction_coefficient, s.viscous_damping_n_m_s_per_rad,
                        s.torque_floor_n_m);
  return code;
}

}  // namespace shuttle::planner::testing
