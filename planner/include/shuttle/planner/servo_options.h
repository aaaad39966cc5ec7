// The options every integrated-servo request shares (max rate, stroke for
// a rate, settings for a rate, feasible settings): how the envelope is made
// and planned on, and what the drive does around each move.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "shuttle/planner/drive_timing.h"
#include "shuttle/planner/planner_options.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::planner {

struct ServoOptions {
  PlannerOptions planner;
  double dwell_ms = kDefaultDwellMs;                    // [ms] programmed after each move
  double move_done_delay_ms = kDefaultMoveDoneDelayMs;  // [ms] extra per-move delay
  DriveTimingSettings timing;  // the drive's per-move timing (drive_timing.h)

  absl::Status Validate() const;
  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

}  // namespace shuttle::planner
