// Checks and time averages over one sampled cycle, shared by the thermal and
// energy reports.
#pragma once

#include "absl/status/status.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

// Checks that `cycle` has at least 2 samples at strictly increasing finite
// times and finite motor torque, net torque and speed columns of its length.
absl::Status ValidateCycle(const SampledTrajectory& cycle);

// Returns the time average over `cycle` of `values` (one per sample), by the
// trapezoid rule on its time column [unit of values].
double CycleMean(const SampledTrajectory& cycle, const Eigen::ArrayXd& values);

}  // namespace shuttle::planner
