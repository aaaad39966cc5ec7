// The hardware abstraction layer: one motor-driven stage ("axis") as the
// service sees it, whatever drives it (the virtual physics stage, a Teknic
// ClearPath-SC through sFoundation, ...).
//
// State machine (every backend reports it the same way):
//
//   kDisabled --Enable()--> kReady --StartMove()/StartTrajectory()--> kMoving
//   kMoving --motion ends--> kReady          kMoving --Stop(kRamp|kAbrupt)--> kReady
//   any --Stop(kEStop) or e-stop input--> kEStopped   (latched)
//   any --backend fault (tracking error, lost link, travel, host watchdog)--> kFaulted
//   kFaulted / kEStopped --Clear()--> kDisabled     kReady --Disable()--> kDisabled
//
//   kDisabled: no torque. Allows Describe, ReadState, Enable, Clear, Stop.
//   kReady:    enabled and holding position. Allows everything but Clear (a no-op).
//   kMoving:   a move or trajectory runs. StartMove/StartTrajectory give ABORTED
//              (busy); Stop ends the motion; telemetry flows.
//   kFaulted:  motion refused (FAILED_PRECONDITION) until Clear(); the fault
//              is in AxisStatus::fault.
//   kEStopped: motion refused (FAILED_PRECONDITION) until Clear().
//
// Host watchdog: the host (the server's motion loop) shows it still runs by
// reading telemetry (or KeepAlive()). A moving axis whose host has been
// silent for its watchdog period (a backend setting) ramps to a stop by
// itself and faults with kAlertHostWatchdog, whatever the host is doing.
//
// Public methods are non-virtual: they check the state machine and the
// limits, time the call and turn any backend exception into an
// absl::Status, then forward to the protected Do*() virtuals. No exception
// crosses this interface.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace shuttle::hal {

enum class AxisState { kDisabled, kReady, kMoving, kFaulted, kEStopped };

enum class StopKind {
  kRamp,    // decelerate at the axis's stop ramp, stay enabled
  kAbrupt,  // stop as fast as the drive can, stay enabled
  kEStop,   // abrupt stop and latch kEStopped until Clear()
};

struct AxisCapabilities {
  bool vendor_moves = true;            // StartMove: distance, limits, dwell, cycles
  bool streamed_trajectories = false;  // StartTrajectory: sampled positions
  // The axis's clock waits for its telemetry reader (a simulation on an
  // accelerated clock): a slow reader slows the motion instead of losing it.
  bool paced_by_reader = false;
};

// The drive's own per-move timing (METHOD.md section 7): what the drive adds
// to every move beyond its profile. A backend fills it from its configuration
// or, where it can, from the drive itself; the server's predictions for the
// axis use it wherever a request does not give these values.
struct DriveTiming {
  double ras_delay_ms = 0.0;            // [ms] RAS jerk-limit smoothing delay per move
  double move_done_verify_ms = 0.0;     // [ms] Move Done verify time (time constant)
  double in_range_window_counts = 0.0;  // [counts] In Range window of Move Done
  std::string source;                   // e.g. "configured", "read from the drive at enable"
};

struct AxisDescription {
  std::string name;      // e.g. "axis0"
  std::string backend;   // "virtual", "clearpath"
  std::string stage;     // stage-model name, e.g. "reference"
  AxisCapabilities capabilities;
  double encoder_counts_per_rev = 0.0;  // [counts/rev]
  double lead_m = 0.0;                  // [m/rev] platform travel per motor revolution
  double travel_m = 0.0;                // [m] usable travel from the home position (0..travel)
  double max_vel_limit_rpm = 0.0;       // [rpm] highest velocity limit accepted
  double max_acc_limit_rpm_s = 0.0;     // [rpm/s] highest acceleration limit accepted
  double servo_rate_hz = 0.0;           // [Hz] control loop rate, where known
  // [counts] Following error past which the drive shuts down; 0 = not known.
  double tracking_limit_counts = 0.0;
  DriveTiming drive_timing;             // the drive's per-move timing
};

// A vendor-style reciprocating move: out by `distance_counts`, back by the
// same, `cycles` times, each move followed by `dwell_ms`.
struct VendorMove {
  int64_t distance_counts = 0;  // [counts] one way, > 0
  double vel_limit_rpm = 0.0;   // [rpm] > 0
  double acc_limit_rpm_s = 0.0; // [rpm/s] > 0
  double dwell_ms = 0.0;        // [ms] >= 0, after each move
  int cycles = 1;               // out-and-back repetitions, >= 1
};

// A sampled trajectory to follow (backends with streamed_trajectories).
struct TrajectoryMove {
  double sample_period_s = 0.0;      // [s] between positions
  std::vector<double> position_m;    // [m] one cycle, starting and ending at 0
  int cycles = 1;                    // repetitions, >= 1
};

// One telemetry sample.
struct AxisSample {
  double time_s = 0.0;                // [s] since the motion started (axis clock)
  double position_m = 0.0;            // [m] measured (encoder), from home
  double velocity_m_s = 0.0;          // [m/s] measured
  double torque_n_m = 0.0;            // [N m] motor torque (commanded current, measured)
  double commanded_position_m = 0.0;  // [m] the move generator's position
  uint32_t alerts = 0;                // backend alert bits (AxisAlert)
};

// Alert bits in AxisSample::alerts and AxisStatus::alerts.
enum AxisAlert : uint32_t {
  kAlertNone = 0,
  kAlertTrackingError = 1u << 0,  // following error past the limit: shutdown
  kAlertTravelLimit = 1u << 1,    // position past the travel limits
  kAlertLinkLost = 1u << 2,       // no answer from the drive
  kAlertEStop = 1u << 3,          // e-stop input or request
  kAlertTorqueSaturated = 1u << 4,  // torque at the envelope (warning, not a fault)
  kAlertHostWatchdog = 1u << 5,   // the host was silent past the watchdog: ramped to a stop
};

struct AxisStatus {
  AxisState state = AxisState::kDisabled;
  uint32_t alerts = 0;
  std::string fault;             // why kFaulted / kEStopped, empty otherwise
  AxisSample last;               // the latest sample
  int completed_cycles = 0;      // of the current or last motion
  int64_t telemetry_dropped = 0; // samples dropped because the reader fell behind
};

class Axis {
 public:
  virtual ~Axis() = default;
  Axis(const Axis&) = delete;
  Axis& operator=(const Axis&) = delete;

  AxisDescription Describe() const;
  absl::Status Enable();
  absl::Status Disable();
  // Refuses (FAILED_PRECONDITION) unless kReady, ABORTED while kMoving,
  // INVALID_ARGUMENT for bad values, OUT_OF_RANGE past the travel; nothing
  // moves on refusal.
  absl::Status StartMove(const VendorMove& move);
  absl::Status StartTrajectory(const TrajectoryMove& move);
  absl::Status Stop(StopKind kind);
  absl::Status Clear();
  AxisStatus ReadStatus() const;
  // Appends telemetry samples to `out` (at most `max_samples`), waiting up to
  // `wait` for the first; returns early when motion ends. Returns the number
  // appended.
  size_t ReadTelemetry(std::vector<AxisSample>& out, size_t max_samples, absl::Duration wait);
  // Tells the axis its host still runs (ReadTelemetry and StartMove do too).
  void KeepAlive();

 protected:
  Axis();

  // How long the host has been silent (since KeepAlive, ReadTelemetry or
  // StartMove): what a backend's own loop compares with its watchdog period.
  absl::Duration SinceHostContact() const;

  virtual AxisDescription DoDescribe() const = 0;
  virtual absl::Status DoEnable() = 0;
  virtual absl::Status DoDisable() = 0;
  virtual absl::Status DoStartMove(const VendorMove& move) = 0;
  virtual absl::Status DoStartTrajectory(const TrajectoryMove& move);  // UNIMPLEMENTED
  virtual absl::Status DoStop(StopKind kind) = 0;
  virtual absl::Status DoClear() = 0;
  virtual AxisStatus DoReadStatus() const = 0;
  virtual size_t DoReadTelemetry(std::vector<AxisSample>& out, size_t max_samples,
                                 absl::Duration wait) = 0;

 private:
  // Serialises the state-changing calls (enable, start, stop, clear).
  mutable std::mutex command_mutex_;
  std::atomic<int64_t> host_contact_ns_;  // [ns] steady clock of the last host contact
};

const char* AxisStateName(AxisState state);
const char* StopKindName(StopKind kind);

// Checks a vendor move against an axis description (counts > 0, limits in
// range, dwell and cycles sane, stroke within travel).
absl::Status ValidateVendorMove(const AxisDescription& axis, const VendorMove& move);

}  // namespace shuttle::hal
