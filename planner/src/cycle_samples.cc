// Validation and trapezoid-rule averages of sampled cycles.
#include "shuttle/planner/cycle_samples.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace shuttle::planner {

absl::Status ValidateCycle(const SampledTrajectory& cycle) {
  const Eigen::Index n = cycle.time_s.size();
  if (n < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("cycle.time_s: ", n, " samples, a cycle needs at least 2"));
  }
  if (cycle.motor_torque_n_m.size() != n || cycle.net_torque_n_m.size() != n ||
      cycle.speed_rpm.size() != n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "cycle: ", n, " times but ", cycle.motor_torque_n_m.size(), " motor torques, ",
        cycle.net_torque_n_m.size(), " net torques and ", cycle.speed_rpm.size(), " speeds"));
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!std::isfinite(cycle.time_s[k]) || (k > 0 && !(cycle.time_s[k] > cycle.time_s[k - 1]))) {
      return absl::InvalidArgumentError(absl::StrCat("cycle.time_s[", k, "] = ", cycle.time_s[k],
                                                     ": times must be finite and increasing"));
    }
    if (!std::isfinite(cycle.motor_torque_n_m[k]) || !std::isfinite(cycle.net_torque_n_m[k]) ||
        !std::isfinite(cycle.speed_rpm[k])) {
      return absl::InvalidArgumentError(absl::StrCat(
          "cycle sample ", k, ": motor torque ", cycle.motor_torque_n_m[k], " N m, net torque ",
          cycle.net_torque_n_m[k], " N m and speed ", cycle.speed_rpm[k], " rpm must be finite"));
    }
  }
  return absl::OkStatus();
}

double CycleMean(const SampledTrajectory& cycle, const Eigen::ArrayXd& values) {
  const Eigen::Index n = cycle.time_s.size();
  double integral = 0.0;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    integral += 0.5 * (values[k] + values[k + 1]) * (cycle.time_s[k + 1] - cycle.time_s[k]);
  }
  return integral / (cycle.time_s[n - 1] - cycle.time_s[0]);
}

}  // namespace shuttle::planner
