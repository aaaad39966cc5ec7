// The drive's estimate of motor angle and speed from whole encoder counts:
// a model-driven, critically damped alpha-beta observer. It predicts with
// the torque the drive applied (minus its nominal friction model) over
// I_eff and corrects with the count reading, so the speed estimate neither
// lags the acceleration nor carries the count-to-count quantisation steps
// (one count per 100 us tick is about 94 rpm on a 6400-count encoder).
#pragma once

namespace shuttle::hal::virtual_stage {

class SpeedObserver {
 public:
  // `dt_s` [s] servo period; `bandwidth_hz` [Hz] observer bandwidth (both
  // poles at exp(-2 pi bandwidth dt)); `inertia_kg_m2`, `coulomb_n_m`,
  // `viscous_n_m_s_per_rad`: the drive's nominal model of the load.
  SpeedObserver(double dt_s, double bandwidth_hz, double inertia_kg_m2, double coulomb_n_m,
                double viscous_n_m_s_per_rad);

  // Resets the estimate to `angle_rad` [rad] at rest.
  void Reset(double angle_rad);
  // Advances one period: `torque_n_m` [N m] applied over the last period,
  // `measured_rad` [rad] the reading at its end.
  void Update(double torque_n_m, double measured_rad);

  double angle_rad() const { return angle_rad_; }
  double speed_rad_s() const { return speed_rad_s_; }

 private:
  double dt_s_;
  double alpha_;  // [-] position gain
  double beta_;   // [-] speed gain (times dt)
  double inv_inertia_;
  double coulomb_n_m_;
  double viscous_;
  double angle_rad_ = 0.0;
  double speed_rad_s_ = 0.0;
};

}  // namespace shuttle::hal::virtual_stage
