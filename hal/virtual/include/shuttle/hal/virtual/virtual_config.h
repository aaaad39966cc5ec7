// Typed configuration of the virtual (physics) stage: the stage model it
// simulates, its servo and clock, the vendor's protective limits, and the
// faults to inject. Parsed once (by the server, from its config file) and
// validated here.
//
// The stage model is what the planner uses too; what the planner does not
// know about (the injected extra friction, the sensor noise) lives in
// VirtualFaults and is added to the simulated plant only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "shuttle/planner/motor.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/drive_timing.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::hal::virtual_stage {

// How simulated time relates to the wall clock.
enum class ClockMode {
  kRealTime,     // paced to the wall clock (sleeps in 1 ms chunks of simulated time)
  kAccelerated,  // as fast as the machine runs; telemetry is never dropped
};

// Faults and plant deviations injected by configuration. A timed fault fires
// once in the life of the axis: in the first motion that runs that long.
struct VirtualFaults {
  /// [s] Time into a motion at which the link to the drive is lost: the axis
  /// faults (kAlertLinkLost), the drive's watchdog stops the motor, telemetry
  /// ends. Unset = never. >= 0.
  std::optional<double> lost_link_after_s;
  /// [s] Time into a motion at which the e-stop input asserts: abrupt stop,
  /// torque off, kEStopped latched until Clear(). Unset = never. >= 0.
  std::optional<double> e_stop_after_s;
  /// [s] Time into a motion at which the drive shuts down for a tracking
  /// error whatever the error is (kAlertTrackingError, torque off). Unset =
  /// never. >= 0.
  std::optional<double> tracking_shutdown_after_s;
  /// [N m] Coulomb friction added to the simulated plant (not to the model
  /// the servo and the planner use), >= 0.
  double extra_coulomb_n_m = 0.0;
  /// [N m s/rad] Viscous friction added to the simulated plant, >= 0.
  double extra_viscous_n_m_s_per_rad = 0.0;
  /// [N m per 1000 cycles] Wear: Coulomb friction the simulated plant gains
  /// every 1,000 cycles the axis completes (over its life, across motions;
  /// the drive's tuning and the planner do not follow), >= 0.
  double wear_coulomb_n_m_per_1000_cycles = 0.0;
  /// [N m s/rad per 1000 cycles] Wear: viscous friction gained likewise, >= 0.
  double wear_viscous_n_m_s_per_rad_per_1000_cycles = 0.0;
  /// [kg m^2] Inertia added to the simulated plant (an unmodelled coupling or
  /// load the planner does not know about), >= 0.
  double extra_inertia_kg_m2 = 0.0;
  /// [counts] Standard deviation of Gaussian noise on the position reading
  /// (before quantisation to whole counts), >= 0.
  double position_noise_counts = 0.0;
  /// Seed of the noise generator (runs are reproducible for a given seed).
  uint64_t seed = 1;
};

struct VirtualAxisConfig {
  // --- identity and physics ---
  /// Axis name the server exposes, e.g. "axis0"; non-empty.
  std::string axis_name = "axis0";
  /// The simulated stage (motor curve, screw, masses, friction, floor,
  /// travel). stage.travel_m sets the travel limits (0 = unlimited).
  planner::StageModel stage = planner::ReferenceStage();
  /// Which motor curve saturates the torque.
  planner::TorqueLevel torque_level = planner::TorqueLevel::kPeak;

  // --- clock and telemetry ---
  /// [Hz] Servo (and integration) rate, in [1000, 100000].
  double servo_rate_hz = 10000.0;
  /// [Hz] Telemetry sampling rate, in (0, servo_rate_hz].
  double telemetry_rate_hz = 1000.0;
  /// Real-time pacing (default) or as fast as possible.
  ClockMode clock = ClockMode::kRealTime;
  /// [samples] Telemetry kept for ReadTelemetry, in [16, 10000000]. When it is
  /// full, kRealTime drops the oldest (counted in telemetry_dropped) and
  /// kAccelerated waits for the reader.
  size_t telemetry_buffer_samples = 100000;

  // --- the servo ---
  /// [Hz] Closed-loop bandwidth of the position servo (natural frequency of
  /// its linear region), in (0, servo_rate_hz / 20]. It sets how fast a
  /// lagging axis settles onto its target, hence the move-done time.
  double servo_bandwidth_hz = 200.0;
  /// [Hz] Bandwidth of the observer that estimates speed from the encoder
  /// counts, in [servo_bandwidth_hz, servo_rate_hz / 4]. Higher follows
  /// faster but passes more count noise into the torque, which clips at the
  /// envelope and costs speed (with 1 kHz, 3 counts of noise already trip
  /// the tracking limit at the reference settings; 400 Hz tolerates 10).
  double observer_bandwidth_hz = 400.0;
  /// [-] Share of the least braking the envelope gives over [0, speed cap]
  /// (BrakeTorque / I_eff) that the servo plans with when it catches up a
  /// lag; it never plans with more than the commanded acceleration either.
  /// The rest is the margin that keeps the approach from overshooting. In
  /// (0, 1].
  double catch_up_brake_fraction = 0.95;
  /// Catch up a lag on the braking curve (PTOS, see servo.h); false = a plain
  /// linear PD at any error, which overshoots when it saturates.
  bool time_optimal_catch_up = true;
  /// The drive's own model (servo feedforward, speed observer, catch-up
  /// braking, torque floor) uses the simulated plant's inertia and friction,
  /// model plus the injected extras, as a drive auto-tuned on its load does
  /// (ClearPath's auto-tune); false = the stage model's, a drive tuned for a
  /// load it does not carry. The planner never sees the extras either way.
  bool servo_tuned_to_plant = true;

  // --- the vendor's move generator and protective behaviour ---
  /// [ms] RAS jerk-limit delay: the window of the moving-average filter on
  /// the command (ras_filter.h), in [0, 60]. Default: the planner's.
  double ras_delay_ms = planner::kDefaultRasDelayMs;
  /// [ms] Move Done verify time: the position must stay in the In Range
  /// window this long after the command ended, in [0, 1000].
  double move_done_verify_ms = planner::kDefaultMoveDoneVerifyMs;
  /// [counts] Move Done's In Range window around the move's target, in
  /// [1, 100000].
  double in_range_window_counts = planner::kDefaultInRangeWindowCounts;
  /// [ms] Extra delay after Move Done, per move, in [0, 60000].
  double move_done_delay_ms = planner::kDefaultMoveDoneDelayMs;
  /// [counts] After a stop, the axis counts as settled once the measured
  /// position is this close to the hold target, > 0.
  double in_position_window_counts = 20.0;
  /// [rpm] ... and the measured speed below this, > 0.
  double in_position_speed_rpm = 10.0;
  /// [counts] Following error (commanded minus measured position) past which
  /// the drive shuts down (kAlertTrackingError, torque off), > 0. On the
  /// reference stage the reference settings (3000 rpm, 299,880 rpm/s) lag
  /// by at most about 2,440 counts, whatever the stroke; twice that
  /// acceleration limit lags about 3,350 and trips, ten times about 3,900.
  double tracking_limit_counts = 3200.0;
  /// [ms] Host watchdog (kRealTime): a moving axis whose host has not read
  /// telemetry for this long ramps to a stop by itself and faults
  /// (kAlertHostWatchdog). 0 = off, else in [20, 60000]. kAccelerated needs
  /// none: its clock waits for its reader, so a silent host stalls it.
  double host_watchdog_ms = 500.0;
  /// [rpm/s] Deceleration of Stop(kRamp), > 0; during a move, more (up to
  /// what the envelope brakes) where that is needed to stop short of the
  /// move's target.
  double stop_decel_rpm_s = 100000.0;
  /// [m] Slack of the travel limits [0, travel]: the axis faults
  /// (kAlertTravelLimit) past [-margin, travel + margin], and a move must end
  /// within them, >= 0.
  double travel_margin_m = 0.001;
  /// [rpm] Highest velocity limit accepted; 0 = the motor's speed limit.
  /// In [0, motor.max_speed_rpm].
  double max_vel_limit_rpm = 0.0;
  /// [rpm/s] Highest acceleration limit accepted; 0 = ten times what the
  /// envelope gives at standstill (T_m'(0) / I_eff), >= 0.
  double max_acc_limit_rpm_s = 0.0;

  // --- faults ---
  VirtualFaults faults;

  // Checks every field; the message names the field and its value.
  absl::Status Validate() const;
};

const char* ClockModeName(ClockMode mode);

}  // namespace shuttle::hal::virtual_stage
