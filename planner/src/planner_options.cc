// Validation of the shared planner options.
#include "shuttle/planner/planner_options.h"

#include "absl/strings/str_cat.h"

namespace shuttle::planner {

absl::Status PlannerOptions::Validate() const {
  if (nodes < kMinNodes || nodes > kMaxNodes) {
    return absl::InvalidArgumentError(
        absl::StrCat("nodes = ", nodes, ": must be in [", kMinNodes, ", ", kMaxNodes, "]"));
  }
  if (mode == PlannerMode::kPaper && nodes % 4 != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "nodes = ", nodes, ": paper mode steps a quarter period, so nodes must be a multiple of 4"));
  }
  return absl::OkStatus();
}

const char* PlannerModeName(PlannerMode mode) {
  return mode == PlannerMode::kPhysical ? "physical" : "paper";
}

}  // namespace shuttle::planner
