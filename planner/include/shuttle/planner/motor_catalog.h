// The motor catalogue: motors parsed from the CSV format of planner/motors/
// (see its README). The files in planner/motors/ are embedded at build time;
// reading other files is the server's (server/motor_files.h): the planner
// does no file I/O.
#pragma once

#include <string>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/planner/motor.h"

namespace shuttle::planner {

// Parses one motor file's text; `name` becomes the motor's name. Errors name
// the line.
absl::StatusOr<MotorModel> ParseMotorCsv(absl::string_view name, absl::string_view text);

// The names of the embedded motors, sorted.
std::vector<std::string> EmbeddedMotorNames();

// An embedded motor by name; NOT_FOUND lists the known names.
absl::StatusOr<MotorModel> EmbeddedMotor(absl::string_view name);

}  // namespace shuttle::planner
