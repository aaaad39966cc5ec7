// Motor files named in the server's config: read from disk and parsed with
// the planner's catalogue format (planner/motor_catalog.h). The planner
// itself does no file I/O.
#pragma once

#include <cstddef>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/motor.h"

namespace shuttle::server {

// [bytes] The largest motor file read (a curve of 256 points is a few kB).
inline constexpr size_t kMaxMotorFileBytes = 1 << 20;

// Reads and parses a motor file; the motor's name is the file name without
// ".csv". NOT_FOUND when the file cannot be read, FAILED_PRECONDITION when it
// is not a regular file, OUT_OF_RANGE past kMaxMotorFileBytes; the parser's
// errors name the line.
absl::StatusOr<planner::MotorModel> LoadMotorFile(const std::string& path);

}  // namespace shuttle::server
