// Validation of the shared planner options.
#include "shuttle/planner/planner_options.h"

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"

namespace shuttle::planner {

absl::Status ValidateNodes(int nodes, bool paper_steps, absl::string_view field) {
  if (nodes < kMinNodes || nodes > kMaxNodes) {
    return base::InvalidField(field, nodes,
                              absl::StrCat("must be in [", kMinNodes, ", ", kMaxNodes, "]"));
  }
  if (paper_steps && nodes % 4 != 0) {
    return base::InvalidField(
        field, nodes,
        absl::StrCat("paper mode steps a quarter period, so ", field, " must be a multiple of 4"));
  }
  return absl::OkStatus();
}

absl::Status PlannerOptions::Validate() const {
  return ValidateNodes(nodes, mode == PlannerMode::kPaper);
}

const char* PlannerModeName(PlannerMode mode) {
  return mode == PlannerMode::kPhysical ? "physical" : "paper";
}

}  // namespace shuttle::planner
