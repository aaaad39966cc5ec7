// Shared helpers of the virtual-stage tests: an accelerated configuration,
// an enabled axis, running a motion to its end while draining telemetry,
// and waiting with a hang guard (never a timing assertion).
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "absl/time/time.h"
#include "shuttle/hal/axis.h"
#include "shuttle/hal/virtual/virtual_axis.h"
#include "shuttle/hal/virtual/virtual_config.h"

namespace shuttle::hal::virtual_stage::testing {

// Bound on every wait: only a guard against hangs.
inline constexpr absl::Duration kHangGuard = absl::Seconds(120);

// Returns the default config on the accelerated clock.
VirtualAxisConfig AcceleratedConfig();

// Returns an enabled axis for `config` (fails the test on error).
std::unique_ptr<VirtualAxis> MakeEnabledAxis(const VirtualAxisConfig& config);

// Returns a vendor move of `stroke_m` [m] on the reference stage's encoder.
VendorMove MoveOf(const VirtualAxisConfig& config, double stroke_m, double vel_rpm,
                  double acc_rpm_s, double dwell_ms, int cycles);

// What a motion left behind.
struct RunRecord {
  std::vector<AxisSample> samples;
  AxisStatus status;    // after the motion ended
  double wall_s = 0.0;  // [s] wall time from start to end
  bool ended = false;   // false: the hang guard fired
};

// Drains `axis`'s telemetry until its motion ends (the axis left kMoving
// and no sample is left), at most kHangGuard.
RunRecord DrainUntilEnd(Axis& axis);

// Starts `move` on `axis` (fails the test when refused) and drains it.
RunRecord RunMotion(Axis& axis, const VendorMove& move);

// Waits until `condition` holds, at most kHangGuard; returns whether it did.
bool WaitUntil(const std::function<bool()>& condition);

}  // namespace shuttle::hal::virtual_stage::testing
