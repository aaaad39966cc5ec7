// The values a Plan assumed (issue 25, item 4): every value the plan rests
// on that neither the request nor the stage it named gave, so the answer
// says what it leans on. A custom stage's unstated mechanical values are
// the conversion layer's to list (it knows which fields the request gave).
#pragma once

#include <vector>

#include "shuttle/planner/servo_options.h"
#include "shuttle/planner/stage.h"
#include "shuttle/server/plan/plan_types.h"

namespace shuttle::server {

// The motor's curves when estimated or unstated, the thermal and energy
// placeholders, the default tracking limit and the drive timing defaults.
std::vector<Assumption> PlanAssumptions(const planner::StageModel& stage,
                                        const planner::ServoOptions& options,
                                        const ReportOptions& reports);

}  // namespace shuttle::server
