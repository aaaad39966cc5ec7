// The vendor move's defaults, one definition for the planner, the server
// and the clients (the PlanOptions fields they fill when a request leaves
// them unset).
#pragma once

namespace shuttle::base {

// Default dwell [ms] after each move: the reference hardware runs used 1 ms.
inline constexpr double kDefaultDwellMs = 1.0;
// Default extra delay [ms] per move, on top of the drive's modelled timing
// (planner/drive_timing.h): none.
inline constexpr double kDefaultMoveDoneDelayMs = 0.0;

}  // namespace shuttle::base
