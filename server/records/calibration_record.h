// A saved calibration as the core reads it: the per-move overhead fitted for
// an axis (plan/calibrate.h), stored in the run database in its wire form.
#pragma once

#include <string>

#include "shuttle/planner/vendor.h"

namespace shuttle::server {

struct CalibrationRecord {
  std::string axis;
  double per_move_overhead_ms = 0.0;    // [ms] fitted
  double overhead_correction_ms = 0.0;  // [ms] fitted minus modelled: what predictions add
  std::string source;                   // e.g. "measured rate 2.5 Hz"
  std::string created_at;               // RFC 3339, UTC; set when saved
  planner::VendorSettings vendor_settings;  // the settings it was fitted on
  double measured_cycle_hz = 0.0;       // [Hz]
};

}  // namespace shuttle::server
