// Shared helpers of the ClearPathAxis tests: a fast test configuration, an
// axis over a fake drive, and waiting on a condition with a hang guard.
#pragma once

#include <functional>
#include <memory>

#include "absl/time/time.h"
#include "fake_clearpath_node.h"
#include "gtest/gtest.h"
#include "shuttle/hal/axis.h"
#include "shuttle/hal/clearpath/clearpath_axis.h"
#include "shuttle/hal/clearpath/clearpath_config.h"

namespace shuttle::hal::clearpath::testing {

// Bound on every wait in these tests: only a guard against hangs, never a
// timing assertion.
inline constexpr absl::Duration kHangGuard = absl::Seconds(20);

// Returns a config that polls fast and times out only after the hang guard.
ClearPathAxisConfig TestConfig();

// Returns an axis over `drive` with `config` (fails the test on error).
std::unique_ptr<ClearPathAxis> MakeAxis(const std::shared_ptr<FakeDrive>& drive,
                                        const ClearPathAxisConfig& config = TestConfig());

// Waits until `condition` holds, at most kHangGuard; returns whether it held.
bool WaitUntil(const std::function<bool()>& condition);

// Waits until `axis` leaves kMoving; returns whether it did.
bool WaitForMotionEnd(Axis& axis);

// Returns a reciprocating move of `cycles` cycles of 1000 counts.
VendorMove TestMove(int cycles, double dwell_ms = 2.0);

}  // namespace shuttle::hal::clearpath::testing
