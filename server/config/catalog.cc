// Named stages and motors.
#include "shuttle/server/config/catalog.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/motor_catalog.h"
#include "shuttle/planner/reference_stage.h"

namespace shuttle::server {

Catalog Catalog::Embedded() {
  Catalog catalog;
  for (const std::string& name : planner::EmbeddedMotorNames()) {
    if (auto motor = planner::EmbeddedMotor(name); motor.ok()) catalog.AddMotor(*std::move(motor));
  }
  catalog.AddStage(planner::ReferenceStage());
  return catalog;
}

void Catalog::AddMotor(planner::MotorModel motor) {
  const std::string name = motor.name;
  motors_[name] = std::move(motor);
}

void Catalog::AddStage(planner::StageModel stage) {
  const std::string name = stage.name;
  stages_[name] = std::move(stage);
}

absl::StatusOr<planner::MotorModel> Catalog::Motor(const std::string& name) const {
  const auto it = motors_.find(name);
  if (it != motors_.end()) return it->second;
  return base::FieldStatus(
      absl::StatusCode::kNotFound,
      {"catalog_name", absl::StrCat("'", name, "'"),
       absl::StrCat("not in the catalogue (known: ", absl::StrJoin(MotorNames(), ", "), ")")});
}

absl::StatusOr<planner::StageModel> Catalog::Stage(const std::string& name) const {
  const auto it = stages_.find(name);
  if (it != stages_.end()) return it->second;
  return base::FieldStatus(
      absl::StatusCode::kNotFound,
      {"stage_name", absl::StrCat("'", name, "'"),
       absl::StrCat("not configured (known: ", absl::StrJoin(StageNames(), ", "), ")")});
}

std::vector<std::string> Catalog::MotorNames() const {
  std::vector<std::string> names;
  for (const auto& [name, motor] : motors_) names.push_back(name);
  return names;
}

std::vector<std::string> Catalog::StageNames() const {
  std::vector<std::string> names;
  for (const auto& [name, stage] : stages_) names.push_back(name);
  return names;
}

}  // namespace shuttle::server
