// The stages and motors a server knows by name: the embedded catalogue plus
// what its config adds.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/planner/stage.h"

namespace shuttle::server {

class Catalog {
 public:
  // The embedded motors and the reference stage.
  static Catalog Embedded();

  void AddMotor(planner::MotorModel motor);
  void AddStage(planner::StageModel stage);

  absl::StatusOr<planner::MotorModel> Motor(const std::string& name) const;
  absl::StatusOr<planner::StageModel> Stage(const std::string& name) const;
  std::vector<std::string> MotorNames() const;
  std::vector<std::string> StageNames() const;

 private:
  std::map<std::string, planner::MotorModel> motors_;
  std::map<std::string, planner::StageModel> stages_;
};

}  // namespace shuttle::server
