// Unit conversion between the drive's units and SI.
#include "shuttle/hal/clearpath/units.h"

#include <cmath>

namespace shuttle::hal::clearpath {

ClearPathUnits::ClearPathUnits(double counts_per_rev, double lead_m, double peak_torque_n_m)
    : counts_per_rev_(counts_per_rev), lead_m_(lead_m), peak_torque_n_m_(peak_torque_n_m) {}

double ClearPathUnits::CountsToMetres(double counts) const {
  return counts / counts_per_rev_ * lead_m_;
}

int64_t ClearPathUnits::MetresToCounts(double metres) const {
  return std::llround(metres / lead_m_ * counts_per_rev_);
}

double ClearPathUnits::RpmToMetresPerSecond(double rpm) const { return rpm / 60.0 * lead_m_; }

double ClearPathUnits::MetresPerSecondToRpm(double metres_per_second) const {
  return metres_per_second / lead_m_ * 60.0;
}

double ClearPathUnits::TorquePercentToNewtonMetres(double percent) const {
  return percent / 100.0 * peak_torque_n_m_;
}

}  // namespace shuttle::hal::clearpath
