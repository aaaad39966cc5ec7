// RMS torque against the rated curve, and the time allowed at overload.
#include "shuttle/planner/thermal.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/cycle_samples.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {

absl::Status ThermalOptions::Validate() const {
  if (!(std::isfinite(time_constant_s) && time_constant_s >= 1e-3 && time_constant_s <= 1e7)) {
    return base::InvalidField("time_constant_s", time_constant_s, "must be in [1e-3, 1e7] s");
  }
  return absl::OkStatus();
}

absl::StatusOr<ThermalCheck> CheckThermal(const MotorModel& motor, const SampledTrajectory& cycle,
                                          const ThermalOptions& options) {
  SHUTTLE_RETURN_IF_ERROR(options.Validate());
  SHUTTLE_RETURN_IF_ERROR(ValidateCycle(cycle));
  if (motor.rated.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "motor.rated: motor '", motor.name, "' has no rated curve to check the cycle against"));
  }
  ThermalCheck c;
  const Eigen::Index n = cycle.time_s.size();
  c.period_s = cycle.time_s[n - 1] - cycle.time_s[0];
  c.rms_torque_n_m = std::sqrt(CycleMean(cycle, cycle.motor_torque_n_m.square()));
  c.peak_torque_n_m = cycle.motor_torque_n_m.abs().maxCoeff();
  c.rms_speed_rpm = std::sqrt(CycleMean(cycle, cycle.speed_rpm.square()));
  c.rated_torque_n_m = motor.rated.TorqueAt(RpmToRadPerS(c.rms_speed_rpm));
  c.time_constant_s = options.time_constant_s;
  c.continuous = c.rms_torque_n_m <= c.rated_torque_n_m;
  c.thermal_load = c.rated_torque_n_m > 0.0
                       ? std::pow(c.rms_torque_n_m / c.rated_torque_n_m, 2)
                       : (c.rms_torque_n_m > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  if (c.continuous) {
    c.time_allowed_s = std::numeric_limits<double>::infinity();
    c.binding = {Limit::kNone, c.rms_speed_rpm,
                 absl::StrFormat("RMS torque %.3g N m is within the rated %.3g N m at the RMS "
                                 "speed of %.0f rpm: holds continuously",
                                 c.rms_torque_n_m, c.rated_torque_n_m, c.rms_speed_rpm)};
    return c;
  }
  const double ratio = c.rated_torque_n_m / c.rms_torque_n_m;
  c.time_allowed_s = -c.time_constant_s * std::log1p(-ratio * ratio);
  c.binding = {Limit::kThermal, c.rms_speed_rpm,
               absl::StrFormat("RMS torque %.3g N m exceeds the rated %.3g N m at the RMS speed "
                               "of %.0f rpm (thermal load %.3g): about %.4g s from cold with a "
                               "%.4g s thermal time constant",
                               c.rms_torque_n_m, c.rated_torque_n_m, c.rms_speed_rpm,
                               c.thermal_load, c.time_allowed_s, c.time_constant_s)};
  return c;
}

}  // namespace shuttle::planner
