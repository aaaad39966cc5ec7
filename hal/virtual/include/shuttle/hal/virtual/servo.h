// The drive's position servo: feedforward of the commanded acceleration
// times I_eff plus the nominal friction, and a PD loop on the position and
// speed errors, tuned from I_eff to a closed-loop bandwidth well below the
// servo rate. The motor then saturates what it asks for (see plant.h).
//
// The loop is a proximate time-optimal servo (PTOS, Workman 1987; the
// standard fix for a saturating PD): near the command it is a critically
// damped PD at natural frequency w_n (speed gain k_v = 2 w_n, position gain
// k_p = w_n^2); far behind, its speed demand is the braking curve
// sqrt(2 a |e|) for a planned deceleration `a`, so a lagging axis closes the
// gap at full torque and brakes onto the target instead of overshooting it.
// The two parts join with equal value and slope at |e| = 8 a / k_v^2.
// The speed demand is kept within the motor's speed limit.
#pragma once

namespace shuttle::hal::virtual_stage {

// The drive's nominal model of its load (what the planner knows too).
struct ServoPlantModel {
  double inertia_kg_m2 = 0.0;          // [kg m^2] I_eff
  double coulomb_n_m = 0.0;            // [N m]
  double viscous_n_m_s_per_rad = 0.0;  // [N m s/rad]
  double speed_limit_rad_s = 0.0;      // [rad/s] the motor's speed limit, > 0
};

class PositionServo {
 public:
  // `bandwidth_hz` [Hz] > 0: natural frequency of the linear region.
  PositionServo(const ServoPlantModel& model, double bandwidth_hz);

  // Sets the deceleration [rad/s^2] the servo plans with when it catches up
  // a lag; <= 0 makes the loop a plain linear PD everywhere (no braking
  // curve), which overshoots a target it approaches at saturated torque.
  void SetCatchUpDeceleration(double decel_rad_s2);

  // Returns the torque demand [N m] (before the motor's saturation) for the
  // command `angle_rad` [rad], `speed_rad_s` [rad/s], `acc_rad_s2`
  // [rad/s^2], given the measured angle [rad] and the estimated speed [rad/s].
  double Torque(double angle_rad, double speed_rad_s, double acc_rad_s2, double measured_rad,
                double speed_estimate_rad_s) const;

  double speed_gain_per_s() const { return kv_; }      // [1/s] k_v
  double position_gain_per_s2() const { return kp_; }  // [1/s^2] k_p

 private:
  // Returns the nominal friction torque [N m] at `speed_rad_s` [rad/s],
  // Coulomb smoothed over +/- 1 rad/s.
  double Friction(double speed_rad_s) const;

  ServoPlantModel model_;
  double kv_ = 0.0;
  double kp_ = 0.0;
  double decel_ = 1.0;        // [rad/s^2] planned catch-up deceleration
  double linear_zone_ = 0.0;  // [rad] |e| below which the loop is linear
};

}  // namespace shuttle::hal::virtual_stage
