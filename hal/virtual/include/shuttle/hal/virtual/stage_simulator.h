// The virtual stage's simulation core, one servo tick at a time and single
// threaded (VirtualAxis runs it on its own thread and clock): the vendor
// move generator, the drive's observer and position servo, the motor's
// torque saturation, the mechanics and the encoder, plus the drive's
// protective behaviour (tracking-error shutdown, travel limits, e-stop) and
// the faults injected by configuration. Deterministic for a given config.
//
// It never calls the planner's predictor or closed forms: it integrates the
// dynamics. From the planner it takes only the stage model and the torque
// envelope the motor saturates on.
//
// No allocation in Tick().
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "shuttle/hal/axis.h"
#include "shuttle/hal/virtual/encoder.h"
#include "shuttle/hal/virtual/move_generator.h"
#include "shuttle/hal/virtual/plant.h"
#include "shuttle/hal/virtual/servo.h"
#include "shuttle/hal/virtual/speed_observer.h"
#include "shuttle/hal/virtual/virtual_config.h"
#include "shuttle/planner/envelope.h"

namespace shuttle::hal::virtual_stage {

// Why the simulated drive faulted.
enum class SimFaultKind {
  kNone,
  kTrackingError,           // following error past the limit: torque off
  kForcedTrackingShutdown,  // injected: the same shutdown at a configured time
  kTravelLimit,             // measured position past the travel limits: brake, torque off
  kLinkLost,                // injected: the link is gone; the drive's watchdog stops it
  kEStopInput,              // injected: the e-stop input asserted: brake, torque off
};

struct SimFault {
  SimFaultKind kind = SimFaultKind::kNone;
  double time_s = 0.0;  // [s] into the motion
  double value = 0.0;   // [counts] the following error, or [m] the position
};

// Returns the axis state a fault leaves (kFaulted or kEStopped).
AxisState FaultState(SimFaultKind kind);
// Returns the alert bit of a fault.
uint32_t FaultAlert(SimFaultKind kind);
// Returns a sentence saying what happened, for AxisStatus::fault.
std::string DescribeFault(const SimFault& fault, double tracking_limit_counts, double travel_m);

class StageSimulator {
 public:
  // What drives the torque.
  enum class Mode {
    kOff,       // torque off; the body coasts on friction until at rest
    kHold,      // servo holds the target; nothing to simulate
    kSequence,  // a vendor move sequence runs
    kStopping,  // a ramp stop runs
    kBraking,   // maximum braking torque until the speed passes zero
    kSettling,  // servo on a fixed target, until the axis is in position
  };

  // Validates `config` and builds the envelope; the body rests at home with
  // torque off.
  static absl::StatusOr<std::unique_ptr<StageSimulator>> Create(const VirtualAxisConfig& config);

  // --- commands, between ticks ---
  // Turns the servo on, holding the measured position.
  void Enable();
  // Turns the torque off.
  void Disable();
  // Starts `move` (already checked against the axis limits) from the held
  // target; OUT_OF_RANGE when it would leave the travel. Resets the motion
  // clock and the telemetry sampling.
  absl::Status StartSequence(const VendorMove& move);
  // Stops: kRamp ramps at the stop deceleration and holds; kAbrupt brakes
  // at maximum torque and holds; kEStop brakes and turns the torque off.
  // Ignored with the torque off.
  void Stop(StopKind kind);
  // Forgets the fault (the link is back); the torque stays off.
  void ClearFault();

  // Advances one servo period.
  void Tick();

  // --- results ---
  // Returns whether ticks are needed: a sequence, a stop, settling or
  // coasting, and then until the telemetry tick whose sample shows the axis
  // at rest (a motion's last sample is one at rest).
  bool busy() const;
  // Returns whether the last Tick() produced a telemetry sample (sample()).
  bool sample_due() const { return sample_due_; }
  const AxisSample& sample() const { return sample_; }  // the latest sample
  // Returns the latest fault (kind kNone when there was none); a new one
  // shows as a change of fault_count().
  const SimFault& fault() const { return fault_; }
  int64_t fault_count() const { return fault_count_; }
  Mode mode() const { return mode_; }
  int completed_cycles() const { return generator_.completed_cycles(); }
  // Cycles completed over the axis's life (what a wearing stage wears by).
  int64_t lifetime_cycles() const { return lifetime_cycles_; }
  double motion_time_s() const;          // [s] since StartSequence
  double dt_s() const { return dt_s_; }  // [s] servo period

  // The limits this axis accepts: the config's, or the derived defaults.
  double max_vel_limit_rpm() const { return max_vel_limit_rpm_; }      // [rpm]
  double max_acc_limit_rpm_s() const { return max_acc_limit_rpm_s_; }  // [rpm/s]
  const planner::TorqueEnvelope& envelope() const { return envelope_; }
  // Returns the true mechanics (for tests: the drive only sees the encoder).
  const Plant& plant() const { return plant_; }

 private:
  StageSimulator(const VirtualAxisConfig& config, const planner::TorqueEnvelope& envelope);

  // Enters `kind` at motion time `t_s` with `value` (see SimFault).
  void EnterFault(SimFaultKind kind, double t_s, double value);
  // Checks the protective limits and the injected faults on the reading
  // `measured_rad` [rad] at motion time `t_s` [s].
  void CheckProtection(double t_s, double measured_rad);
  // Starts braking; afterwards hold (servo on) or turn the torque off.
  void StartBraking(bool then_hold);
  // Returns the measured angle [rad] of the last reading.
  double MeasuredRad() const { return encoder_.CountsToRad(static_cast<double>(counts_)); }
  // Fills sample_ from the present state at motion time `t_s`.
  void FillSample(double t_s, double torque_n_m, bool saturated);
  // Returns whether the mode needs ticks (busy() without the final sample).
  bool ModeBusy() const;

  const VirtualAxisConfig config_;
  const planner::TorqueEnvelope envelope_;
  const double dt_s_;
  const double metres_per_rad_;
  const double window_rad_;    // [rad] in-position window
  const double window_rad_s_;  // [rad/s] at-rest speed
  const double in_range_rad_;  // [rad] Move Done's In Range window
  const double tracking_limit_rad_;
  const double
      brake_decel_rad_s2_;  // [rad/s^2] least braking the envelope gives, times the fraction
  double max_vel_limit_rpm_ = 0.0;
  double max_acc_limit_rpm_s_ = 0.0;

  Plant plant_;
  Encoder encoder_;
  SpeedObserver observer_;
  PositionServo servo_;
  MoveGenerator generator_;

  Mode mode_ = Mode::kOff;
  bool brake_then_hold_ = false;
  int64_t ticks_ = 0;  // servo periods since construction
  int64_t motion_start_tick_ = 0;
  int64_t next_sample_tick_ = 0;  // in periods since the motion start
  int64_t samples_taken_ = 0;
  double ticks_per_sample_ = 1.0;
  int64_t counts_ = 0;            // [counts] last reading
  double last_torque_n_m_ = 0.0;  // [N m] applied over the last period
  double coast_s_ = 0.0;          // [s] coasting with the torque off
  double settling_s_ = 0.0;       // [s] in kSettling so far
  bool sample_due_ = false;
  int64_t lifetime_cycles_ = 0;  // completed over the axis's life
  int sequence_cycles_seen_ = 0;  // of the running sequence, already in lifetime_cycles_
  bool final_sample_pending_ = false;  // the motion ended: one more sample at rest
  double final_deadline_s_ = 0.0;      // [s] motion time to give up waiting for it
  AxisSample sample_;
  uint32_t alerts_ = 0;  // latched fault alerts
  SimFault fault_;
  int64_t fault_count_ = 0;
  bool link_lost_ = false;
  bool fired_lost_link_ = false;
  bool fired_e_stop_ = false;
  bool fired_tracking_ = false;
};

}  // namespace shuttle::hal::virtual_stage
