// Unit conversion between the drive's units (counts, rpm, % torque) and the
// axis's SI units (m, m/s, N m), from the screw lead and the encoder
// resolution.
#pragma once

#include <cstdint>

namespace shuttle::hal::clearpath {

class ClearPathUnits {
 public:
  // `counts_per_rev` [counts/rev] > 0, `lead_m` [m/rev] > 0, `peak_torque_n_m`
  // [N m] = 100 % of the drive's torque scale.
  ClearPathUnits(double counts_per_rev, double lead_m, double peak_torque_n_m);

  // Converts encoder counts to platform travel [m].
  double CountsToMetres(double counts) const;
  // Converts platform travel [m] to encoder counts, rounded to the nearest count.
  int64_t MetresToCounts(double metres) const;
  // Converts motor speed [rpm] to platform speed [m/s].
  double RpmToMetresPerSecond(double rpm) const;
  // Converts platform speed [m/s] to motor speed [rpm].
  double MetresPerSecondToRpm(double metres_per_second) const;
  // Converts the drive's torque [% of its maximum] to motor torque [N m].
  double TorquePercentToNewtonMetres(double percent) const;

  double counts_per_rev() const { return counts_per_rev_; }  // [counts/rev]
  double lead_m() const { return lead_m_; }                  // [m/rev]

 private:
  double counts_per_rev_;   // [counts/rev]
  double lead_m_;           // [m/rev]
  double peak_torque_n_m_;  // [N m]
};

}  // namespace shuttle::hal::clearpath
