// C++ field paths to wire paths.
#include "wire_paths.h"

#include <utility>

#include "absl/strings/str_replace.h"

namespace shuttle::server {

std::string WireFieldPath(const std::string& cpp_path) {
  // Where the planner's struct and the request message part ways: each pair
  // is a path fragment and its wire spelling, replaced wherever it occurs
  // (the fragments occur in no other field's name).
  static const std::pair<const char*, const char*> kRenames[] = {
      {".points[", "["},                              // TorqueSpeedCurve::points -> repeated CurvePoint
      {"load_mass_kg", "load_kg"},                    // StageModel
      {"measured_inertia_kg_m2", "effective_inertia_kg_m2"},
      {"measured_coulomb_n_m", "coulomb_torque_n_m"},
      {"fixed_rate.profile.ramp_fraction", "fixed_rate.ramp_fraction"},  // FixedRateGoal
  };
  std::string path = cpp_path;
  for (const auto& [from, to] : kRenames) path = absl::StrReplaceAll(path, {{from, to}});
  return path;
}

}  // namespace shuttle::server
