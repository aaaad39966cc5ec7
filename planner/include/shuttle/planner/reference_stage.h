// The paper's reference stage (Machines 12(12):934, 2024, Table 1 and §3),
// shipped as the named stage "reference".
#pragma once

#include "shuttle/planner/stage.h"

namespace shuttle::planner {

inline constexpr char kReferenceStageName[] = "reference";
inline constexpr char kReferenceMotorName[] = "teknic-clearpath-schp-3426.estimate";

// Returns the reference stage with `load_kg` [kg] on the platform.
StageModel ReferenceStage(double load_kg = 0.0);

}  // namespace shuttle::planner
